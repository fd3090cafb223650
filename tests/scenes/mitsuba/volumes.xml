<?xml version="1.0" encoding="utf-8"?>
<!-- A scene of Mitsuba 3's heterogeneous medium and gridvolume, as spbpm reads
     them, rendered by Mitsuba as tests/references/mitsuba/volumes.exr: a smoke
     plume (plume.vol, 24^3 cells, densest on its bottom face) in the unit cube
     that its to_world turns upright, inside a null cube larger than the grid (no
     medium beyond the grid's faces), with Mitsuba's default albedo (0.75) and
     phase; and coarse cells (cells.vol, 5 x 4 x 3) in the file's own box
     (use_grid_bbox), turned, coloured and forward-scattering, inside a cube
     that fits that box. The grids come from tests/scenes/make_volumes.py. -->
<scene version="3.0.0">
    <default name="res" value="64"/>
    <integrator type="volpath"><integer name="max_depth" value="16"/></integrator>

    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world"><lookat origin="0, 1.2, 4.5" target="0, 0.5, 0" up="0, 1, 0"/></transform>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
        </film>
    </sensor>

    <volume type="gridvolume" id="plume-grid">
        <string name="filename" value="plume.vol"/>
        <string name="filter_type" value="trilinear"/>
        <string name="wrap_mode" value="clamp"/>
        <transform name="to_world"><scale value="1.2"/><rotate x="1" angle="-90"/><translate x="-1.4" y="0.02" z="0.6"/></transform>
    </volume>
    <medium type="heterogeneous" id="plume">
        <ref name="sigma_t" id="plume-grid"/>
        <float name="scale" value="4"/>
    </medium>
    <shape type="cube">
        <transform name="to_world"><scale value="0.7"/><translate x="-0.8" y="0.72" z="0"/></transform>
        <bsdf type="null"/>
        <ref name="interior" id="plume"/>
    </shape>

    <shape type="cube">
        <transform name="to_world">
            <scale x="1" y="0.5" z="0.3"/><translate z="0.3"/>
            <scale value="0.6"/><rotate y="1" angle="30"/><translate x="0.8" y="0.35"/>
        </transform>
        <bsdf type="null"/>
        <medium type="heterogeneous" name="interior">
            <volume type="gridvolume" name="sigma_t">
                <string name="filename" value="cells.vol"/>
                <boolean name="use_grid_bbox" value="true"/>
                <transform name="to_world"><scale value="0.6"/><rotate y="1" angle="30"/><translate x="0.8" y="0.35"/></transform>
            </volume>
            <float name="scale" value="3"/>
            <rgb name="albedo" value="0.9, 0.7, 0.5"/>
            <phase type="hg"><float name="g" value="0.5"/></phase>
        </medium>
    </shape>

    <shape type="rectangle">
        <transform name="to_world"><scale value="3"/><rotate x="1" angle="-90"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.6, 0.6, 0.6"/></bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="0.8" y="0.8"/><rotate x="1" angle="90"/><translate x="0.3" y="2.5"/></transform>
        <emitter type="area"><rgb name="radiance" value="8, 7, 6"/></emitter>
    </shape>
    <emitter type="constant"><rgb name="radiance" value="0.2, 0.25, 0.3"/></emitter>
</scene>
