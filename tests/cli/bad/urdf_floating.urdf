<?xml version="1.0"?>
<robot name="r">
  <link name="base"/>
  <link name="l1"/>
  <joint name="j1" type="floating"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/></joint>
</robot>
