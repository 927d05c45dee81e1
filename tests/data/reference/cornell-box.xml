<?xml version="1.0" encoding="utf-8"?>
<!-- Written by scripts/reference/mitsuba-scene.ts from the project's compiled scene; do not edit. -->
<scene version="3.0.0">
  <default name="spp" value="64"/>
  <integrator type="path"><integer name="max_depth" value="9"/></integrator>
  <sensor type="perspective">
    <string name="fov_axis" value="x"/><float name="fov" value="39.34819714450128"/>
    <float name="near_clip" value="0.01"/><float name="far_clip" value="1e7"/>
    <transform name="to_world"><lookat origin="-780, 0, 280" target="-779, 0, 280" up="0, 0, 1"/></transform>
    <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
    <film type="hdrfilm"><integer name="width" value="256"/><integer name="height" value="256"/><string name="pixel_format" value="rgb"/><string name="component_format" value="float32"/><rfilter type="box"/></film>
  </sensor>
  <shape type="rectangle"><transform name="to_world"><matrix value="280 0 0 280 0 280 0 0 0 0 1 0 0 0 0 1"/></transform><bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0.6444796819705821 0.6444796819705821 0.6444796819705821"/></bsdf></bsdf></shape>
  <shape type="rectangle"><transform name="to_world"><matrix value="280 0 0 280 0 -280 -1.2246467991473532e-16 0 0 3.429011037612589e-14 -1 560 0 0 0 1"/></transform><bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0.6444796819705821 0.6444796819705821 0.6444796819705821"/></bsdf></bsdf></shape>
  <shape type="rectangle"><transform name="to_world"><matrix value="1.7145055188062946e-14 0 -1 560 0 280 0 0 280 0 6.123233995736766e-17 280 0 0 0 1"/></transform><bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0.6444796819705821 0.6444796819705821 0.6444796819705821"/></bsdf></bsdf></shape>
  <shape type="rectangle"><transform name="to_world"><matrix value="280 0 0 280 0 1.7145055188062946e-14 -1 280 0 280 6.123233995736766e-17 280 0 0 0 1"/></transform><bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0.39157247774972326 0.014443843596092545 0.011612245179743887"/></bsdf></bsdf></shape>
  <shape type="rectangle"><transform name="to_world"><matrix value="280 0 0 280 0 1.7145055188062946e-14 1 -280 0 -280 6.123233995736766e-17 280 0 0 0 1"/></transform><bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0.027320891639074897 0.25415209433082675 0.02315336617811041"/></bsdf></bsdf></shape>
  <shape type="rectangle"><transform name="to_world"><matrix value="65 0 0 300 0 -80 -1.2246467991473532e-16 0 0 9.797174393178826e-15 -1 559 0 0 0 1"/></transform><bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0.6444796819705821 0.6444796819705821 0.6444796819705821"/></bsdf></bsdf><emitter type="area"><rgb name="radiance" value="14 11.078171164656823 7.728159621168002"/></emitter></shape>
  <shape type="sphere"><point name="center" value="370 110 100"/><float name="radius" value="100"/><bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0.7454042095403874 0.7454042095403874 0.7454042095403874"/></bsdf></bsdf></shape>
  <shape type="sphere"><point name="center" value="200 -120 100"/><float name="radius" value="100"/><bsdf type="twosided"><bsdf type="conductor"><string name="material" value="none"/></bsdf></bsdf></shape>
</scene>
