<?xml version="1.0" encoding="utf-8"?>
<!-- The smoke of scene.yaml in Mitsuba 3's XML; the same image. Its cloud is an
     OpenVDB grid, which Mitsuba 3 itself does not read: a gridvolume of a .vdb
     file is spbpm's extension (docs/mitsuba-scenes.md), the vdb medium of
     scene.yaml. -->
<scene version="3.0.0">
    <include filename="../cornell-box/room.xml"/>

    <integrator type="volpath">
        <integer name="max_depth" value="64"/>
    </integrator>

    <bsdf type="dielectric" id="glass">
        <float name="int_ior" value="1.5"/>
        <float name="ext_ior" value="1"/>
    </bsdf>

    <!-- The smoke's boundary: the unit cube [-1,1]^3 made [-0.8, 0.8] x [-0.2, 0.7] x [-0.8, 0.8]. -->
    <shape type="cube" id="smoke-bounds">
        <transform name="to_world"><scale x="0.8" y="0.45" z="0.8"/><translate y="0.25"/></transform>
        <bsdf type="null"/>
        <medium type="heterogeneous" name="interior">
            <volume type="gridvolume" name="sigma_t">
                <string name="filename" value="smoke.vdb"/>
                <string name="grid" value="density"/>
            </volume>
            <float name="scale" value="8"/>
            <float name="albedo" value="0.9"/>
            <phase type="hg"><float name="g" value="0.4"/></phase>
        </medium>
    </shape>

    <!-- The glass sphere below the cloud (top at y = -0.3), touching the floor. -->
    <shape type="sphere">
        <point name="center" x="0.25" y="-0.65" z="0.15"/>
        <float name="radius" value="0.35"/>
        <ref id="glass"/>
    </shape>
</scene>
