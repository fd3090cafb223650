<?xml version="1.0" encoding="utf-8"?>
<!-- A scene of Mitsuba 3's normalmap and bumpmap that spbpm reads, rendered by Mitsuba as
     tests/references/mitsuba/bumpy.exr (bench/references/render_xml_reference.py):
     an egg-crate of bumps (tests/scenes/textures/normals.png, raw) bending the
     shading normals of a diffuse floor, a rough copper wall, a rough plastic
     sphere (twosided), a gold cube and a glass sphere, and two
     sheets seen from their backs: a twosided around the normalmap (the frame
     flipped, then bent) and a normalmap around a twosided (the bent normal
     seen from behind); and the bumps of two height maps on a cylinder and a
     disk. A low point light rakes across the bumps. -->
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

    <texture type="bitmap" id="bumps">
        <string name="filename" value="../textures/normals.png"/>
        <boolean name="raw" value="true"/>
        <transform name="to_uv"><scale value="3"/></transform>
    </texture>

    <!-- the floor: a bumpy diffuse, one-sided -->
    <shape type="rectangle">
        <transform name="to_world"><scale value="3"/><rotate x="1" angle="-90"/></transform>
        <bsdf type="normalmap">
            <ref name="normalmap" id="bumps"/>
            <bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.65, 0.6"/></bsdf>
        </bsdf>
    </shape>
    <!-- the back wall: bumpy rough copper -->
    <shape type="rectangle">
        <transform name="to_world"><scale x="3" y="1.5"/><translate y="1.5" z="-1.5"/></transform>
        <bsdf type="normalmap">
            <ref name="normalmap" id="bumps"/>
            <bsdf type="roughconductor"><string name="material" value="Cu"/><float name="alpha" value="0.25"/></bsdf>
        </bsdf>
    </shape>
    <!-- a twosided rough plastic sphere, the map over its own (sphere) coordinates -->
    <shape type="sphere">
        <point name="center" x="-0.8" y="0.45" z="0.1"/>
        <float name="radius" value="0.45"/>
        <bsdf type="twosided">
            <bsdf type="normalmap">
                <texture type="bitmap" name="normalmap">
                    <string name="filename" value="../textures/normals.png"/>
                    <boolean name="raw" value="true"/>
                    <transform name="to_uv"><scale x="4" y="2"/></transform>
                </texture>
                <bsdf type="roughplastic">
                    <float name="alpha" value="0.2"/>
                    <rgb name="diffuse_reflectance" value="0.2, 0.35, 0.7"/>
                </bsdf>
            </bsdf>
        </bsdf>
    </shape>
    <!-- a hammered gold cube: a smooth conductor, bent, without the shadow terminator -->
    <shape type="cube">
        <transform name="to_world"><scale value="0.3"/><rotate y="1" angle="30"/><translate x="0.45" y="0.31" z="0.3"/></transform>
        <bsdf type="normalmap">
            <ref name="normalmap" id="bumps"/>
            <boolean name="use_shadowing_function" value="false"/>
            <bsdf type="conductor"><string name="material" value="Au"/></bsdf>
        </bsdf>
    </shape>
    <!-- a glass sphere, its normals not mirrored where the view is behind them -->
    <shape type="sphere">
        <point name="center" x="1.1" y="0.3" z="0.9"/>
        <float name="radius" value="0.3"/>
        <bsdf type="normalmap">
            <ref name="normalmap" id="bumps"/>
            <boolean name="flip_invalid_normals" value="false"/>
            <bsdf type="dielectric"/>
        </bsdf>
    </shape>
    <!-- a bumped rough aluminium cylinder and a bumped diffuse disk on the floor: the
         heights' slopes along each shape's own dp/du and dp/dv -->
    <shape type="cylinder">
        <point name="p0" x="-0.15" y="0" z="1.1"/>
        <point name="p1" x="-0.15" y="0.55" z="1.1"/>
        <float name="radius" value="0.15"/>
        <bsdf type="twosided">
            <bsdf type="bumpmap">
                <texture type="bitmap" name="height">
                    <string name="filename" value="../textures/grey.png"/>
                    <boolean name="raw" value="true"/>
                    <transform name="to_uv"><scale x="3" y="2"/></transform>
                </texture>
                <float name="scale" value="0.05"/>
                <bsdf type="roughconductor"><string name="material" value="Al"/><float name="alpha" value="0.2"/></bsdf>
            </bsdf>
        </bsdf>
    </shape>
    <shape type="disk">
        <transform name="to_world"><scale value="0.35"/><rotate x="1" angle="-90"/><translate x="0.95" y="0.003" z="1.45"/></transform>
        <bsdf type="bumpmap">
            <texture type="bitmap" name="height"><string name="filename" value="../textures/linear.exr"/></texture>
            <float name="scale" value="0.02"/>
            <bsdf type="diffuse"><rgb name="reflectance" value="0.75, 0.7, 0.4"/></bsdf>
        </bsdf>
    </shape>
    <!-- two sheets that face away from the camera: a twosided around the normalmap,
         and a normalmap around a twosided -->
    <shape type="rectangle">
        <transform name="to_world"><scale x="0.35" y="0.3"/><rotate y="1" angle="160"/><translate x="-0.9" y="1.45" z="-0.6"/></transform>
        <bsdf type="twosided">
            <bsdf type="normalmap">
                <ref name="normalmap" id="bumps"/>
                <bsdf type="diffuse"><rgb name="reflectance" value="0.3, 0.7, 0.3"/></bsdf>
            </bsdf>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="0.35" y="0.3"/><rotate y="1" angle="200"/><translate x="0.5" y="1.45" z="-0.6"/></transform>
        <bsdf type="normalmap">
            <ref name="normalmap" id="bumps"/>
            <bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.7, 0.3"/></bsdf></bsdf>
        </bsdf>
    </shape>

    <!-- the lights: an area light above, a low point light at the right, a dim sky -->
    <shape type="rectangle">
        <transform name="to_world"><scale x="0.6" y="0.35"/><rotate x="1" angle="90"/><translate y="2.6" z="0.4"/></transform>
        <emitter type="area"><rgb name="radiance" value="5, 4.6, 4"/></emitter>
    </shape>
    <emitter type="point">
        <point name="position" x="2.5" y="0.5" z="1.5"/>
        <rgb name="intensity" value="3, 3, 3.3"/>
    </emitter>
    <emitter type="constant"><rgb name="radiance" value="0.08, 0.09, 0.12"/></emitter>
</scene>
