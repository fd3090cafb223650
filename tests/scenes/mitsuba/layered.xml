<?xml version="1.0" encoding="utf-8"?>
<!-- A scene of Mitsuba 3's two-part BSDFs that spbpm reads, rendered by Mitsuba as
     tests/references/mitsuba/layered.exr (bench/references/render_xml_reference.py):
     plastic (its defaults, a given index, textured, nonlinear, tinted mirror,
     one-sided and twosided) and mask (a number and a texture as opacity, over
     diffuse, over roughconductor and over a twosided plastic). Not a blendbsdf
     of a smooth BSDF: Mitsuba 3.9.1 weighs its delta samples wrongly
     (docs/mitsuba-scenes.md). -->
<scene version="3.0.0">
    <default name="res" value="64"/>
    <integrator type="path"><integer name="max_depth" value="12"/></integrator>

    <sensor type="perspective">
        <float name="fov" value="42"/>
        <transform name="to_world"><lookat origin="0, 1.3, 4.2" target="0, 0.45, 0" up="0, 1, 0"/></transform>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
        </film>
    </sensor>

    <texture type="checkerboard" id="holes">
        <float name="color0" value="0.95"/>
        <float name="color1" value="0.1"/>
        <transform name="to_uv"><scale value="6"/></transform>
    </texture>

    <!-- the floor: Mitsuba's default plastic (polypropylene, white-grey), one-sided -->
    <shape type="rectangle">
        <transform name="to_world"><scale value="3"/><rotate x="1" angle="-90"/></transform>
        <bsdf type="plastic"/>
    </shape>
    <!-- the back wall, a warm diffuse behind a veil: a mask of opacity 0.6 over a twosided
         plastic (Mitsuba's twosided takes no BSDF that transmits, a mask included) -->
    <shape type="rectangle">
        <transform name="to_world"><scale x="3" y="1.5"/><translate y="1.5" z="-1.5"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.5, 0.3"/></bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="1.2" y="0.6"/><translate x="0.6" y="0.75" z="-1.1"/></transform>
        <bsdf type="mask">
            <float name="opacity" value="0.6"/>
            <bsdf type="twosided">
                <bsdf type="plastic"><rgb name="diffuse_reflectance" value="0.2, 0.3, 0.8"/></bsdf>
            </bsdf>
        </bsdf>
    </shape>
    <!-- a red plastic sphere of a given index, nonlinear, its mirror tinted -->
    <shape type="sphere">
        <point name="center" x="-0.8" y="0.45" z="0.1"/>
        <float name="radius" value="0.45"/>
        <bsdf type="plastic">
            <float name="int_ior" value="1.7"/>
            <rgb name="diffuse_reflectance" value="0.7, 0.12, 0.1"/>
            <rgb name="specular_reflectance" value="0.9, 0.85, 0.8"/>
            <boolean name="nonlinear" value="true"/>
        </bsdf>
    </shape>
    <!-- a lattice cube: a one-sided mask whose opacity is a checkerboard, over diffuse;
         its faces are seen through each other -->
    <shape type="cube">
        <transform name="to_world"><scale value="0.35"/><rotate y="1" angle="30"/><translate x="0.45" y="0.36" z="0.3"/></transform>
        <bsdf type="mask">
            <ref name="opacity" id="holes"/>
            <bsdf type="diffuse"><rgb name="reflectance" value="0.2, 0.7, 0.3"/></bsdf>
        </bsdf>
    </shape>
    <!-- a half-transparent rough gold sphere -->
    <shape type="sphere">
        <point name="center" x="1.25" y="0.3" z="0.9"/>
        <float name="radius" value="0.3"/>
        <bsdf type="mask">
            <float name="opacity" value="0.5"/>
            <bsdf type="roughconductor"><string name="material" value="Au"/><float name="alpha" value="0.3"/></bsdf>
        </bsdf>
    </shape>
    <!-- a twosided plastic disk of a textured base, named index -->
    <shape type="disk">
        <transform name="to_world"><scale value="0.3"/><rotate x="1" angle="-70"/><translate x="-0.5" y="0.35" z="1.3"/></transform>
        <bsdf type="twosided">
            <bsdf type="plastic">
                <string name="int_ior" value="acrylic glass"/>
                <texture type="checkerboard" name="diffuse_reflectance">
                    <rgb name="color0" value="0.9, 0.8, 0.2"/>
                    <rgb name="color1" value="0.1, 0.2, 0.5"/>
                </texture>
            </bsdf>
        </bsdf>
    </shape>

    <!-- the lights: an area light above, a dim sky -->
    <shape type="rectangle">
        <transform name="to_world"><scale x="0.6" y="0.35"/><rotate x="1" angle="90"/><translate y="2.6" z="0.4"/></transform>
        <emitter type="area"><rgb name="radiance" value="7, 6.5, 5.5"/></emitter>
    </shape>
    <emitter type="constant"><rgb name="radiance" value="0.08, 0.09, 0.12"/></emitter>
</scene>
