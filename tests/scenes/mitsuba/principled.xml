<?xml version="1.0" encoding="utf-8"?>
<!-- A scene of Mitsuba 3's principled BSDF as spbpm reads it, rendered by Mitsuba
     as tests/references/mitsuba/principled.exr (bench/references/render_xml_reference.py):
     its defaults on the floor (one-sided); a brushed metal (metallic, anisotropic,
     its u along the sphere's azimuth); a coated fabric (sheen, sheen_tint,
     clearcoat, spec_tint, specular); a flat subsurface (flatness, eta) with a
     textured base_color and roughness inside a twosided, on a rectangle seen
     from its back; a glossy one sampled at other rates; and a frosted glass
     (spec_trans 1, eta 1.5) in front. -->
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

    <shape type="rectangle">
        <transform name="to_world"><scale value="3"/><rotate x="1" angle="-90"/></transform>
        <bsdf type="principled"/>
    </shape>
    <shape type="sphere">
        <point name="center" x="-1.05" y="0.45" z="0.1"/>
        <float name="radius" value="0.45"/>
        <bsdf type="principled">
            <rgb name="base_color" value="0.9, 0.6, 0.3"/>
            <float name="metallic" value="1"/>
            <float name="roughness" value="0.45"/>
            <float name="anisotropic" value="0.7"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="0" y="0.45" z="0.3"/>
        <float name="radius" value="0.45"/>
        <bsdf type="principled">
            <rgb name="base_color" value="0.7, 0.15, 0.3"/>
            <float name="roughness" value="0.6"/>
            <float name="sheen" value="1"/>
            <float name="sheen_tint" value="0.6"/>
            <float name="clearcoat" value="0.9"/>
            <float name="clearcoat_gloss" value="0.5"/>
            <float name="spec_tint" value="0.5"/>
            <float name="specular" value="0.8"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="1.05" y="0.45" z="0.1"/>
        <float name="radius" value="0.45"/>
        <bsdf type="principled">
            <rgb name="base_color" value="0.3, 0.6, 0.85"/>
            <float name="roughness" value="0.25"/>
            <float name="metallic" value="0.3"/>
            <float name="main_specular_sampling_rate" value="3"/>
            <float name="diffuse_reflectance_sampling_rate" value="0.5"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="0.55" y="0.25" z="1.0"/>
        <float name="radius" value="0.25"/>
        <bsdf type="principled">
            <rgb name="base_color" value="0.95, 0.9, 0.8"/>
            <float name="spec_trans" value="1"/>
            <float name="roughness" value="0.35"/>
            <float name="eta" value="1.5"/>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="0.7" y="0.5"/><rotate y="1" angle="215"/><translate x="0.3" y="1.35" z="-0.9"/></transform>
        <bsdf type="twosided">
            <bsdf type="principled">
                <texture type="bitmap" name="base_color"><string name="filename" value="../textures/grid.png"/></texture>
                <texture type="bitmap" name="roughness"><string name="filename" value="../textures/grey.png"/><boolean name="raw" value="true"/></texture>
                <float name="flatness" value="0.8"/>
                <float name="eta" value="1.7"/>
            </bsdf>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="0.6" y="0.4"/><rotate x="1" angle="90"/><translate x="-0.4" y="2.6" z="0.4"/></transform>
        <emitter type="area"><rgb name="radiance" value="9, 8, 7"/></emitter>
    </shape>
    <emitter type="constant"><rgb name="radiance" value="0.25, 0.3, 0.35"/></emitter>
</scene>
