<?xml version="1.0" encoding="utf-8"?>
<!-- The caustics box of scene.yaml in Mitsuba 3's XML; the same image. -->
<scene version="3.0.0">
    <include filename="../cornell-box/room.xml"/>

    <integrator type="path">
        <integer name="max_depth" value="64"/>
    </integrator>

    <bsdf type="dielectric" id="glass">
        <float name="int_ior" value="1.5"/>
        <float name="ext_ior" value="1"/>
    </bsdf>
    <bsdf type="conductor" id="mirror">
        <spectrum name="specular_reflectance" value="0.95"/>
    </bsdf>

    <shape type="sphere" id="glass-sphere">
        <point name="center" x="-0.42" y="-0.65" z="0.25"/>
        <float name="radius" value="0.35"/>
        <ref id="glass"/>
    </shape>
    <shape type="sphere" id="mirror-sphere">
        <point name="center" x="0.45" y="-0.65" z="-0.35"/>
        <float name="radius" value="0.35"/>
        <ref id="mirror"/>
    </shape>
</scene>
