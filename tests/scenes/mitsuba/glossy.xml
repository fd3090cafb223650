<?xml version="1.0" encoding="utf-8"?>
<!-- A scene of Mitsuba 3's rough BSDFs that spbpm reads, rendered by Mitsuba as
     tests/references/mitsuba/glossy.exr (bench/references/render_xml_reference.py):
     roughconductor with both distributions, named, of a given eta and k, and by
     default (every microfacet a mirror), near-specular, anisotropic (on a
     rectangle and a sphere, along their u), one-sided and twosided;
     roughdielectric with both distributions, of a named and a given index, tinted;
     roughplastic with both distributions, linear and nonlinear; both meshes of a
     serialized file. -->
<scene version="3.0.0">
    <default name="res" value="64"/>
    <integrator type="path"><integer name="max_depth" value="8"/></integrator>

    <sensor type="perspective">
        <float name="fov" value="42"/>
        <transform name="to_world"><lookat origin="0, 1.3, 4.2" target="0, 0.45, 0" up="0, 1, 0"/></transform>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
        </film>
    </sensor>

    <!-- the floor, one-sided diffuse, its front up -->
    <shape type="rectangle">
        <transform name="to_world"><scale value="3"/><rotate x="1" angle="-90"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.65, 0.65, 0.6"/></bsdf>
    </shape>
    <!-- the back wall, twosided rough copper, brushed across (smoother along its u, x) -->
    <shape type="rectangle">
        <transform name="to_world"><scale x="3" y="1.5"/><translate y="1.5" z="-1.5"/></transform>
        <bsdf type="twosided">
            <bsdf type="roughconductor">
                <string name="material" value="Cu"/>
                <float name="alpha_u" value="0.08"/>
                <float name="alpha_v" value="0.3"/>
            </bsdf>
        </bsdf>
    </shape>
    <!-- a brushed aluminium ball, GGX, smooth around its axis (u) and rough along its meridians -->
    <shape type="sphere">
        <point name="center" x="-0.45" y="0.2" z="-0.45"/>
        <float name="radius" value="0.2"/>
        <bsdf type="roughconductor">
            <string name="distribution" value="ggx"/>
            <string name="material" value="Al"/>
            <float name="alpha_u" value="0.05"/>
            <float name="alpha_v" value="0.4"/>
        </bsdf>
    </shape>
    <!-- a GGX sphere of a given index, sampled without visible normals -->
    <shape type="sphere">
        <point name="center" x="-0.8" y="0.45" z="0.1"/>
        <float name="radius" value="0.45"/>
        <bsdf type="roughconductor">
            <string name="distribution" value="ggx"/>
            <float name="alpha_u" value="0.35"/>
            <float name="alpha_v" value="0.35"/>
            <rgb name="eta" value="0.2, 0.9, 1.1"/>
            <rgb name="k" value="3.9, 2.45, 2.1"/>
            <float name="specular_reflectance" value="0.9"/>
            <boolean name="sample_visible" value="false"/>
        </bsdf>
    </shape>
    <!-- frosted glass: GGX, a given index, tinted -->
    <shape type="sphere">
        <point name="center" x="0.35" y="0.4" z="0.55"/>
        <float name="radius" value="0.4"/>
        <bsdf type="roughdielectric">
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.3"/>
            <float name="int_ior" value="1.5"/>
            <rgb name="specular_transmittance" value="0.85, 0.95, 1"/>
        </bsdf>
    </shape>
    <!-- a block of Mitsuba's default roughdielectric (Beckmann 0.1, BK7), clear of the floor
         (a glass face that touches it is a different scene to every renderer) -->
    <shape type="cube">
        <transform name="to_world"><scale x="0.35" y="0.3" z="0.2"/><rotate y="1" angle="25"/><translate x="1.1" y="0.32" z="-0.5"/></transform>
        <bsdf type="roughdielectric"><string name="int_ior" value="bk7"/><string name="ext_ior" value="air"/></bsdf>
    </shape>
    <!-- a near-specular silver disk on the floor (passed on by SPBPM) -->
    <shape type="disk">
        <transform name="to_world"><scale value="0.4"/><rotate x="1" angle="-90"/><translate x="-0.1" y="0.005" z="1.3"/></transform>
        <bsdf type="roughconductor"><string name="material" value="Ag"/><float name="alpha" value="0.04"/></bsdf>
    </shape>
    <!-- Mitsuba's default roughconductor: Beckmann 0.1, mirror microfacets -->
    <shape type="sphere">
        <point name="center" x="1.25" y="0.25" z="0.7"/>
        <float name="radius" value="0.25"/>
        <bsdf type="roughconductor"/>
    </shape>

    <!-- rough plastics: GGX of a given index, Beckmann by default, nonlinear -->
    <shape type="sphere">
        <point name="center" x="-1.25" y="0.22" z="1.1"/>
        <float name="radius" value="0.22"/>
        <bsdf type="roughplastic">
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.2"/>
            <float name="int_ior" value="1.6"/>
            <rgb name="diffuse_reflectance" value="0.7, 0.15, 0.1"/>
        </bsdf>
    </shape>
    <shape type="cube">
        <transform name="to_world"><scale value="0.15"/><rotate y="1" angle="-20"/><translate x="0.85" y="0.15" z="1.4"/></transform>
        <bsdf type="roughplastic">
            <rgb name="diffuse_reflectance" value="0.1, 0.3, 0.6"/>
            <float name="specular_reflectance" value="0.8"/>
            <boolean name="nonlinear" value="true"/>
        </bsdf>
    </shape>

    <!-- the two meshes of a serialized file (tests/scenes/make_serialized.py) -->
    <shape type="serialized">
        <string name="filename" value="../two-meshes.serialized"/>
        <transform name="to_world"><scale value="0.3"/><rotate y="1" angle="30"/><translate x="0.05" y="0.3" z="-0.9"/></transform>
        <bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.75, 0.3"/></bsdf></bsdf>
    </shape>
    <shape type="serialized">
        <string name="filename" value="../two-meshes.serialized"/>
        <integer name="shape_index" value="1"/>
        <transform name="to_world"><scale value="0.3"/><translate x="-1.3" y="0.3" z="-0.8"/></transform>
        <bsdf type="roughconductor"><string name="material" value="Al"/><float name="alpha" value="0.3"/></bsdf>
    </shape>

    <!-- the lights: an area light above, a dim sky -->
    <shape type="rectangle">
        <transform name="to_world"><scale x="0.6" y="0.35"/><rotate x="1" angle="90"/><translate y="2.6" z="0.4"/></transform>
        <emitter type="area"><rgb name="radiance" value="7, 6.5, 5.5"/></emitter>
    </shape>
    <emitter type="constant"><rgb name="radiance" value="0.08, 0.09, 0.12"/></emitter>
</scene>
