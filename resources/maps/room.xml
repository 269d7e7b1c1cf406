<?xml version="1.0" encoding="UTF-8"?>
<!-- cairn-robot's room, the world it drives in when no world file is given: 8 m x 6 m, centred on the
     origin, a 0.5 m square pillar at (2, 1); the robot starts at the origin facing +x.
     No plan image: a 0 x 0 px frame puts the image centre (and so the world origin) at the
     room's centre instead of a plan's bottom-left corner. Walls are centre lines. -->
<LINEMAP version="1">
  <FRAME origin="image-centre" units="m" imageWidth="0" imageHeight="0" cmPerPixel="1"/>
  <LINE rho="3" theta="-1.5707963267948966" x1="-4" y1="-3" x2="4" y2="-3"/>
  <LINE rho="4" theta="0" x1="4" y1="-3" x2="4" y2="3"/>
  <LINE rho="3" theta="1.5707963267948966" x1="4" y1="3" x2="-4" y2="3"/>
  <LINE rho="4" theta="3.141592653589793" x1="-4" y1="3" x2="-4" y2="-3"/>
  <LINE rho="0.75" theta="1.5707963267948966" x1="1.75" y1="0.75" x2="2.25" y2="0.75"/>
  <LINE rho="2.25" theta="0" x1="2.25" y1="0.75" x2="2.25" y2="1.25"/>
  <LINE rho="1.25" theta="1.5707963267948966" x1="2.25" y1="1.25" x2="1.75" y2="1.25"/>
  <LINE rho="1.75" theta="0" x1="1.75" y1="1.25" x2="1.75" y2="0.75"/>
</LINEMAP>
