<?xml version="1.0"?>
<robot name="r">
  <link name="base"/>
  <link name="l1"/>
  <link name="l2"/>
  <joint name="j1" type="continuous"><parent link="base"/><child link="l1"/></joint>
  <joint name="finger" type="continuous"><parent link="l1"/><child link="l2"/>
    <mimic joint="j1" multiplier="2"/></joint>
</robot>
