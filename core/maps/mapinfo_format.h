#pragma once
// The thesis's occupancy-grid XML (SPEC §6, thesis Table 2.1):
//   <MAPINFO><MAPORIGIN>0,0</MAPORIGIN><MAPSIZE>3700,4223</MAPSIZE>
//   <GRIDSIZE>50,50</GRIDSIZE><GRIDDATA>1,1,1,…,0</GRIDDATA></MAPINFO>
// MAPORIGIN, MAPSIZE and GRIDSIZE in centimetres (x,y / width,height); GRIDDATA row-major
// from the origin (row 0 at the origin's y, y up), 0 free, 1 occupied, -1 unknown;
// cols = ⌈MAPSIZE.w / GRIDSIZE.w⌉ (a partial edge cell counts). Unknown elements are
// skipped, so files with extra tags from other tools still open.

#include "maps/map_result.h"
#include "maps/occupancy_grid.h"

#include <string>

namespace cairn::maps {

/// Errors read "SOURCE: line N: ELEMENT: problem".
MapResult<OccupancyGrid> parseMapInfoXml(const std::string &xml, const std::string &sourceName = "MAPINFO");
MapResult<OccupancyGrid> readMapInfoFile(const std::string &path);

/// One line per element; GRIDDATA on one line with no spaces, as the thesis tool wrote it.
std::string mapInfoXml(const OccupancyGrid &grid);
MapStatus writeMapInfoFile(const OccupancyGrid &grid, const std::string &path);

}  // namespace cairn::maps
