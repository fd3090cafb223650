<?xml version="1.0" encoding="utf-8"?>
<!-- Mitsuba 3's envmap, the only light: a sky with a sun (tests/scenes/textures/sky.exr),
     scaled and turned by its to_world, over diffuse, rough and glossy objects;
     rendered by Mitsuba as tests/references/mitsuba/environment.exr
     (bench/references/render_xml_reference.py). -->
<scene version="3.0.0">
    <default name="res" value="64"/>
    <integrator type="path"><integer name="max_depth" value="8"/></integrator>

    <sensor type="perspective">
        <float name="fov" value="45"/>
        <transform name="to_world"><lookat origin="0, 1.6, 4.5" target="0, 0.4, 0" up="0, 1, 0"/></transform>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
        </film>
    </sensor>

    <emitter type="envmap">
        <string name="filename" value="../textures/sky.exr"/>
        <float name="scale" value="0.5"/>
        <transform name="to_world"><rotate y="1" angle="130"/><rotate x="1" angle="-15"/></transform>
    </emitter>

    <shape type="disk">
        <transform name="to_world"><scale value="2.5"/><rotate x="1" angle="-90"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.6, 0.6, 0.55"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="-0.9" y="0.5" z="0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="roughconductor"><string name="material" value="Au"/><float name="alpha" value="0.3"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="0.3" y="0.45" z="0.4"/>
        <float name="radius" value="0.45"/>
        <bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.3, 0.25"/></bsdf></bsdf>
    </shape>
    <shape type="cube">
        <transform name="to_world"><scale value="0.35"/><rotate y="1" angle="20"/><translate x="1.2" y="0.35" z="-0.6"/></transform>
        <bsdf type="roughplastic"><rgb name="diffuse_reflectance" value="0.2, 0.4, 0.7"/><float name="alpha" value="0.2"/></bsdf>
    </shape>
</scene>
