<?xml version="1.0" encoding="utf-8"?>
<!-- The Cornell box of scene.yaml in Mitsuba 3's XML; the same image.
     spbpm render scenes/cornell-box/scene.xml -o OUT.exr
     Mitsuba 3 renders it too. -->
<scene version="3.0.0">
    <include filename="room.xml"/>

    <integrator type="path">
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
</scene>
