<?xml version="1.0" encoding="utf-8"?>
<!-- A scene of the media plugins spbpm reads from Mitsuba 3's XML, rendered by
     Mitsuba as tests/references/mitsuba/media.exr: a homogeneous medium with
     Mitsuba's default albedo (0.75) and an hg phase of its default g (0.8),
     declared once and referenced by name as a null shape's interior (its
     colour scaled: Mitsuba takes an <rgb> extinction only up to 1), a nested
     medium of an isotropic phase beside it, a tent filter, and volpath. -->
<scene version="3.0.0">
    <default name="res" value="64"/>
    <integrator type="volpath"><integer name="max_depth" value="16"/></integrator>

    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world"><lookat origin="0, 1.5, 5" target="0, 0.5, 0" up="0, 1, 0"/></transform>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
            <rfilter type="tent"><float name="radius" value="1.5"/></rfilter>
        </film>
    </sensor>

    <medium type="homogeneous" id="fog">
        <rgb name="sigma_t" value="1.0, 0.667, 0.4"/>
        <float name="scale" value="1.5"/>
        <phase type="hg"/>
    </medium>

    <shape type="rectangle">
        <transform name="to_world"><scale value="3"/><rotate x="1" angle="-90"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.6, 0.6, 0.6"/></bsdf>
    </shape>
    <shape type="cube">
        <transform name="to_world"><scale value="0.6"/><translate x="-0.5" y="0.61" z="0"/></transform>
        <bsdf type="null"/>
        <ref name="interior" id="fog"/>
    </shape>
    <shape type="sphere">
        <point name="center" x="0.8" y="0.5" z="0.3"/>
        <float name="radius" value="0.5"/>
        <bsdf type="null"/>
        <medium type="homogeneous" name="interior">
            <float name="sigma_t" value="3"/>
            <rgb name="albedo" value="0.9, 0.8, 0.95"/>
            <phase type="isotropic"/>
        </medium>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="0.6" y="0.4"/><rotate x="1" angle="90"/><translate y="2.5"/></transform>
        <emitter type="area"><rgb name="radiance" value="8, 7, 6"/></emitter>
    </shape>
    <emitter type="spot">
        <transform name="to_world"><lookat origin="2, 2, 2" target="0, 0.5, 0" up="0, 1, 0"/></transform>
        <float name="cutoff_angle" value="30"/>
        <spectrum name="intensity" value="10"/>
    </emitter>
</scene>
