<?xml version="1.0"?>
<robot name="tree">
  <link name="base_link"/>
  <link name="a"/>
  <link name="b"/>
  <link name="c"/>
  <link name="tip_c"/>
  <link name="d"/>
  <joint name="ja" type="continuous"><parent link="base_link"/><child link="a"/></joint>
  <joint name="jb" type="continuous"><parent link="a"/><child link="b"/></joint>
  <joint name="jc" type="continuous"><parent link="b"/><child link="c"/></joint>
  <joint name="jtip" type="fixed"><parent link="c"/><child link="tip_c"/></joint>
  <joint name="jd" type="continuous"><parent link="a"/><child link="d"/></joint>
</robot>
