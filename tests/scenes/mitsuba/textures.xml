<?xml version="1.0" encoding="utf-8"?>
<!-- A scene of Mitsuba 3's textures that spbpm reads, rendered by Mitsuba as
     tests/references/mitsuba/textures.exr (bench/references/render_xml_reference.py):
     bitmap (8-bit sRGB, one channel, float EXR; bilinear and nearest; repeat,
     mirror and clamp; raw; to_uv) and checkerboard (its defaults, given colours,
     to_uv), as the reflectances of diffuse, roughplastic, roughconductor,
     conductor and thindielectric and the roughness of roughconductor and
     roughdielectric, the indices eta and k of roughconductor, the weight of
     blendbsdf and an area emitter's radiance, nested and referenced, on the texture
     coordinates of every shape (tests/scenes/make_textures.py writes the files). -->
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

    <texture type="bitmap" id="grid"><string name="filename" value="../textures/grid.png"/></texture>
    <texture type="checkerboard" id="checks">
        <rgb name="color0" value="0.75, 0.7, 0.6"/>
        <float name="color1" value="0.15"/>
        <transform name="to_uv"><scale value="4"/></transform>
    </texture>

    <!-- the floor: the sRGB grid, bilinear, repeated 3 times -->
    <shape type="rectangle">
        <transform name="to_world"><scale value="3"/><rotate x="1" angle="-90"/></transform>
        <bsdf type="diffuse">
            <texture type="bitmap" name="reflectance">
                <string name="filename" value="../textures/grid.png"/>
                <transform name="to_uv"><scale value="3"/></transform>
            </texture>
        </bsdf>
    </shape>
    <!-- the back wall: the referenced checkerboard -->
    <shape type="rectangle">
        <transform name="to_world"><scale x="3" y="1.5"/><translate y="1.5" z="-1.5"/></transform>
        <bsdf type="diffuse"><ref name="reflectance" id="checks"/></bsdf>
    </shape>
    <!-- a rough plastic sphere whose base is the float EXR, nearest, mirrored -->
    <shape type="sphere">
        <point name="center" x="-0.8" y="0.45" z="0.1"/>
        <float name="radius" value="0.45"/>
        <bsdf type="roughplastic">
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.3"/>
            <texture type="bitmap" name="diffuse_reflectance">
                <string name="filename" value="../textures/linear.exr"/>
                <string name="filter_type" value="nearest"/>
                <string name="wrap_mode" value="mirror"/>
                <transform name="to_uv"><scale x="2" y="1.5"/></transform>
            </texture>
        </bsdf>
    </shape>
    <!-- a cube in the grey one-channel image, clamped -->
    <shape type="cube">
        <transform name="to_world"><scale value="0.3"/><rotate y="1" angle="25"/><translate x="1.0" y="0.3" z="-0.5"/></transform>
        <bsdf type="twosided"><bsdf type="diffuse">
            <texture type="bitmap" name="reflectance">
                <string name="filename" value="../textures/grey.png"/>
                <string name="wrap_mode" value="clamp"/>
            </texture>
        </bsdf></bsdf>
    </shape>
    <!-- a rough metal PLY quad, its colour Mitsuba's default checkerboard, its
         roughness the EXR's luminance (near-specular in places: SPBPM passes it on;
         not a checkerboard: Mitsuba 3.9.1's checkerboard read as one channel swaps
         its two colours) -->
    <shape type="ply">
        <string name="filename" value="../textures/quad-uv.ply"/>
        <transform name="to_world"><scale value="0.35"/><rotate y="1" angle="30"/><translate x="0.2" y="0.5" z="-0.9"/></transform>
        <bsdf type="twosided"><bsdf type="roughconductor">
            <texture type="bitmap" name="alpha">
                <string name="filename" value="../textures/linear.exr"/>
                <string name="filter_type" value="nearest"/>
                <transform name="to_uv"><scale value="2"/></transform>
            </texture>
            <string name="material" value="Al"/>
            <texture type="checkerboard" name="specular_reflectance"/>
        </bsdf></bsdf>
    </shape>
    <!-- an OBJ quad, its uv flipped (Mitsuba's default), the grid raw and nearest -->
    <shape type="obj">
        <string name="filename" value="../textures/quad-uv.obj"/>
        <transform name="to_world"><scale value="0.3"/><rotate y="1" angle="-35"/><translate x="-1.35" y="0.45" z="-0.6"/></transform>
        <bsdf type="twosided"><bsdf type="diffuse">
            <texture type="bitmap" name="reflectance">
                <string name="filename" value="../textures/grid.png"/>
                <string name="filter_type" value="nearest"/>
                <boolean name="raw" value="true"/>
            </texture>
        </bsdf></bsdf>
    </shape>
    <!-- a checkered disk on the floor, and a standing cylinder in the grid -->
    <shape type="disk">
        <transform name="to_world"><scale value="0.4"/><rotate x="1" angle="-90"/><translate x="0.45" y="0.005" z="1.2"/></transform>
        <bsdf type="diffuse"><ref name="reflectance" id="checks"/></bsdf>
    </shape>
    <shape type="cylinder">
        <point name="p0" x="0.3" y="0" z="0.3"/>
        <point name="p1" x="0.3" y="0.7" z="0.3"/>
        <float name="radius" value="0.18"/>
        <bsdf type="twosided"><bsdf type="diffuse"><ref name="reflectance" id="grid"/></bsdf></bsdf>
    </shape>
    <!-- a smooth mirror framed in the grid, and a pane of tinted thin glass -->
    <shape type="rectangle">
        <transform name="to_world"><scale x="0.35" y="0.25"/><rotate y="1" angle="40"/><translate x="-1.6" y="0.6" z="-1.2"/></transform>
        <bsdf type="conductor"><ref name="specular_reflectance" id="grid"/></bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="0.3" y="0.2"/><rotate y="1" angle="-20"/><translate x="1.3" y="0.25" z="0.9"/></transform>
        <bsdf type="thindielectric">
            <texture type="checkerboard" name="specular_transmittance">
                <rgb name="color0" value="0.9, 0.8, 0.3"/>
                <rgb name="color1" value="0.3, 0.6, 0.9"/>
            </texture>
        </bsdf>
    </shape>

    <!-- a blend of clay and rough gold, by the grey image (raw) -->
    <shape type="sphere">
        <point name="center" x="-0.45" y="0.18" z="1.05"/>
        <float name="radius" value="0.18"/>
        <bsdf type="blendbsdf">
            <texture type="bitmap" name="weight">
                <string name="filename" value="../textures/grey.png"/>
                <boolean name="raw" value="true"/>
            </texture>
            <bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.35, 0.2"/></bsdf>
            <bsdf type="roughconductor"><string name="material" value="Au"/><float name="alpha" value="0.3"/></bsdf>
        </bsdf>
    </shape>
    <!-- a screen on the back wall that emits the grid image (its radiance a texture) -->
    <shape type="rectangle">
        <transform name="to_world"><scale x="0.45" y="0.3"/><translate x="0.95" y="1.25" z="-1.45"/></transform>
        <emitter type="area">
            <texture type="bitmap" name="radiance"><string name="filename" value="../textures/grid.png"/></texture>
        </emitter>
    </shape>
    <!-- a rough metal of textured indices: eta the float EXR (raw), k a checkerboard
         (Mitsuba takes its colours as reflectances: at most 1) -->
    <shape type="sphere">
        <point name="center" x="-1.0" y="0.2" z="0.85"/>
        <float name="radius" value="0.2"/>
        <bsdf type="roughconductor">
            <float name="alpha" value="0.25"/>
            <texture type="bitmap" name="eta">
                <string name="filename" value="../textures/linear.exr"/>
                <boolean name="raw" value="true"/>
            </texture>
            <texture type="checkerboard" name="k">
                <rgb name="color0" value="0.9, 0.6, 0.3"/>
                <rgb name="color1" value="0.2, 0.5, 1.0"/>
                <transform name="to_uv"><scale value="4"/></transform>
            </texture>
        </bsdf>
    </shape>
    <!-- frosted glass whose roughness is the grey image, raw -->
    <shape type="sphere">
        <point name="center" x="1.35" y="0.2" z="0.35"/>
        <float name="radius" value="0.2"/>
        <bsdf type="roughdielectric">
            <string name="distribution" value="ggx"/>
            <texture type="bitmap" name="alpha">
                <string name="filename" value="../textures/grey.png"/>
                <boolean name="raw" value="true"/>
            </texture>
        </bsdf>
    </shape>

    <!-- the lights: an area light above, a dim sky -->
    <shape type="rectangle">
        <transform name="to_world"><scale x="0.6" y="0.35"/><rotate x="1" angle="90"/><translate y="2.6" z="0.4"/></transform>
        <emitter type="area"><rgb name="radiance" value="7, 6.5, 5.5"/></emitter>
    </shape>
    <emitter type="constant"><rgb name="radiance" value="0.08, 0.09, 0.12"/></emitter>
</scene>
