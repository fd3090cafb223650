<?xml version="1.0" encoding="utf-8"?>
<!-- Where each shape's texture coordinates come from, probed: Mitsuba 3 casts
     rays at these shapes and records the uv of every hit
     (bench/references/probe_textures.py writes tests/references/mitsuba/texture-probe.json),
     and tests/test_textures.cpp casts the same rays in spbpm. Each shape is placed
     by a to_world that rotates it, since uv lives in the shape's own space. -->
<scene version="3.0.0">
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world"><lookat origin="0, 0, 20" target="0, 0, 0" up="0, 1, 0"/></transform>
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>
    </sensor>
    <shape type="rectangle">
        <transform name="to_world"><scale x="1.2" y="0.8"/><rotate x="1" angle="30"/><rotate y="1" angle="20"/><translate x="-4" y="4"/></transform>
    </shape>
    <shape type="cube">
        <transform name="to_world"><scale x="0.9" y="0.7" z="1.1"/><rotate x="1" angle="40"/><rotate y="1" angle="-30"/><rotate z="1" angle="15"/><translate y="4"/></transform>
    </shape>
    <shape type="disk">
        <transform name="to_world"><scale value="1.1"/><rotate y="1" angle="35"/><rotate z="1" angle="70"/><translate x="4" y="4"/></transform>
    </shape>
    <shape type="sphere">
        <transform name="to_world"><rotate x="1" angle="50"/><rotate z="1" angle="30"/><scale value="1.2"/><translate x="-4"/></transform>
    </shape>
    <shape type="cylinder">
        <point name="p0" x="-0.3" y="-0.8" z="0.2"/>
        <point name="p1" x="0.4" y="0.9" z="-0.1"/>
        <float name="radius" value="0.7"/>
        <transform name="to_world"><rotate x="1" angle="20"/></transform>
    </shape>
    <shape type="obj">
        <string name="filename" value="../textures/quad-uv.obj"/>
        <transform name="to_world"><rotate y="1" angle="25"/><translate x="4"/></transform>
    </shape>
    <shape type="obj">
        <string name="filename" value="../textures/quad-uv.obj"/>
        <boolean name="flip_tex_coords" value="false"/>
        <transform name="to_world"><rotate y="1" angle="-25"/><translate x="-4" y="-4"/></transform>
    </shape>
    <shape type="ply">
        <string name="filename" value="../textures/quad-uv.ply"/>
        <transform name="to_world"><rotate x="1" angle="-30"/><translate y="-4"/></transform>
    </shape>
    <shape type="serialized">
        <string name="filename" value="../two-meshes.serialized"/>
        <integer name="shape_index" value="1"/>
        <transform name="to_world"><rotate y="1" angle="15"/><translate x="4" y="-4"/></transform>
    </shape>
    <shape type="obj">
        <string name="filename" value="../octahedron.obj"/>
        <transform name="to_world"><scale value="0.9"/><translate y="-7.5"/></transform>
    </shape>
</scene>
