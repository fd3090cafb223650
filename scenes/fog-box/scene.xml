<?xml version="1.0" encoding="utf-8"?>
<!-- The fog box of scene.yaml in Mitsuba 3's XML; the same image. -->
<scene version="3.0.0">
    <include filename="../cornell-box/room.xml"/>

    <integrator type="volpath">
        <integer name="max_depth" value="64"/>
    </integrator>

    <!-- The two boxes: unit cubes [-1,1]^3. -->
    <shape type="cube" id="small-box">
        <transform name="to_world"><scale value="0.3"/><rotate y="1" angle="-17"/><translate x="0.335" y="-0.7" z="0.38"/></transform>
        <ref id="white"/>
    </shape>
    <shape type="cube" id="large-box">
        <transform name="to_world"><scale x="0.3" y="0.61" z="0.3"/><rotate y="1" angle="18.25"/><translate x="-0.33" y="-0.4" z="-0.28"/></transform>
        <ref id="white"/>
    </shape>

    <!-- The fog's boundary: the inside of the box, 0.2 % smaller than the walls. -->
    <shape type="cube" id="fog-bounds">
        <transform name="to_world"><scale value="0.998"/></transform>
        <bsdf type="null"/>
        <medium type="homogeneous" name="interior">
            <rgb name="sigma_t" value="0.8, 0.8, 0.8"/>
            <float name="albedo" value="0.85"/>
            <phase type="hg"><float name="g" value="0.3"/></phase>
        </medium>
    </shape>
</scene>
