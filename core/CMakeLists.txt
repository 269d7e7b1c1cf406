# core/: algorithms, protocol, storage and links. No widget code: nothing here links
# Qt6::Widgets or includes a widget or VTK header. One library target per subfolder.
foreach(part common protocol links team slam fusion store recording fleet sim gamebots maps eval runtime globalmap center)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
