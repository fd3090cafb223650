<?xml version="1.0" encoding="utf-8"?>
<!-- A scene of every surface plugin spbpm reads from Mitsuba 3's XML, rendered by
     Mitsuba as tests/references/mitsuba/surfaces.exr (bench/references/render_xml_reference.py):
     the film's default gaussian filter, one-sided and twosided diffuse, conductors
     named (gold) and of a given eta and k, a tinted dielectric of a named index, a
     thin dielectric pane, instances of a shapegroup, a cylinder, every shape (rectangle, cube, disk,
     sphere, OBJ with its normals, PLY with computed ones) and every light. -->
<scene version="3.0.0">
    <default name="res" value="64"/>
    <integrator type="path"><integer name="max_depth" value="6"/></integrator>

    <sensor type="perspective">
        <float name="fov" value="45"/>
        <transform name="to_world"><lookat origin="0, 1.4, 4.5" target="0, 0.4, 0" up="0, 1, 0"/></transform>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
        </film>
    </sensor>

    <bsdf type="diffuse" id="floor"><rgb name="reflectance" value="0.7, 0.7, 0.65"/></bsdf>
    <bsdf type="twosided" id="red"><bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.15, 0.1"/></bsdf></bsdf>

    <!-- the floor, one-sided, its front up -->
    <shape type="rectangle">
        <transform name="to_world"><scale value="3"/><rotate x="1" angle="-90"/></transform>
        <ref id="floor"/>
    </shape>
    <!-- the back wall, two-sided -->
    <shape type="rectangle">
        <transform name="to_world"><scale x="3" y="1.5"/><translate y="1.5" z="-1.5"/></transform>
        <ref id="red"/>
    </shape>
    <!-- a left wall whose front faces away: seen from its back, black -->
    <shape type="rectangle">
        <transform name="to_world"><scale x="1.5" y="1.5"/><rotate y="1" angle="-90"/><translate x="-1.6" y="1.5"/></transform>
        <ref id="floor"/>
    </shape>
    <shape type="sphere">
        <point name="center" x="-0.6" y="0.4" z="0.4"/>
        <float name="radius" value="0.4"/>
        <bsdf type="dielectric">
            <string name="int_ior" value="water"/>
            <rgb name="specular_transmittance" value="0.8, 0.9, 1"/>
            <float name="specular_reflectance" value="0.7"/>
        </bsdf>
    </shape>
    <shape type="cube">
        <transform name="to_world"><scale value="0.3"/><rotate y="1" angle="30"/><translate x="0.8" y="0.3" z="-0.4"/></transform>
        <bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0.2, 0.6, 0.25"/></bsdf></bsdf>
    </shape>
    <shape type="obj">
        <string name="filename" value="../octahedron.obj"/>
        <transform name="to_world"><scale value="0.4"/><translate x="0" y="0.4" z="-0.8"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.3, 0.4, 0.8"/></bsdf>
    </shape>
    <shape type="ply">
        <string name="filename" value="../octahedron.ply"/>
        <transform name="to_world"><scale value="0.35"/><rotate y="1" angle="20"/><translate x="0.5" y="0.35" z="0.8"/></transform>
        <bsdf type="conductor"><string name="material" value="Au"/><spectrum name="specular_reflectance" value="0.9"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="1.3" y="0.25" z="0.6"/>
        <float name="radius" value="0.25"/>
        <bsdf type="conductor">
            <rgb name="eta" value="0.2, 0.9, 1.1"/>
            <rgb name="k" value="3.9, 2.45, 2.1"/>
        </bsdf>
    </shape>
    <shape type="disk">
        <transform name="to_world"><scale value="0.3"/><rotate x="1" angle="-90"/><translate x="-0.2" y="0.01" z="1.2"/></transform>
        <bsdf type="diffuse"><float name="reflectance" value="0.9"/></bsdf>
    </shape>

    <!-- a tube lying on the floor -->
    <shape type="cylinder">
        <point name="p0" x="-1.3" y="0.15" z="1.0"/>
        <point name="p1" x="-0.7" y="0.15" z="1.5"/>
        <float name="radius" value="0.15"/>
        <bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0.5, 0.3, 0.7"/></bsdf></bsdf>
    </shape>
    <!-- a pair of small cubes, instanced twice -->
    <shape type="shapegroup" id="pair">
        <shape type="cube">
            <transform name="to_world"><scale value="0.1"/><translate x="-0.15" y="0.1"/></transform>
            <bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.7, 0.1"/></bsdf></bsdf>
        </shape>
        <shape type="cube">
            <transform name="to_world"><scale value="0.1"/><translate x="0.15" y="0.1"/></transform>
        </shape>
    </shape>
    <shape type="instance">
        <ref id="pair"/>
        <transform name="to_world"><translate x="1.0" z="1.5"/></transform>
    </shape>
    <shape type="instance">
        <ref id="pair"/>
        <transform name="to_world"><rotate y="1" angle="30"/><translate x="-1.1" z="-0.6"/></transform>
    </shape>
    <!-- a thin glass pane in front of the disk -->
    <shape type="rectangle">
        <transform name="to_world"><scale x="0.45" y="0.3"/><translate x="-0.1" y="0.32" z="1.75"/></transform>
        <bsdf type="thindielectric"><float name="int_ior" value="1.7"/></bsdf>
    </shape>

    <!-- the lights: an area light above, and one of each other kind -->
    <shape type="rectangle">
        <transform name="to_world"><scale x="0.5" y="0.3"/><rotate x="1" angle="90"/><translate y="2.6" z="0.2"/></transform>
        <emitter type="area"><rgb name="radiance" value="6, 5.5, 4.5"/></emitter>
    </shape>
    <emitter type="point">
        <point name="position" x="1.2" y="1.8" z="1.8"/>
        <rgb name="intensity" value="1.5, 1.5, 2"/>
    </emitter>
    <emitter type="spot">
        <transform name="to_world"><lookat origin="-1.2, 2.4, 1.6" target="0, 0, 0" up="0, 1, 0"/></transform>
        <float name="cutoff_angle" value="25"/>
        <rgb name="intensity" value="12, 10, 8"/>
    </emitter>
    <emitter type="directional">
        <vector name="direction" x="-0.3" y="-1" z="-0.2"/>
        <spectrum name="irradiance" value="0.4"/>
    </emitter>
    <emitter type="constant"><rgb name="radiance" value="0.05, 0.07, 0.1"/></emitter>
</scene>
