<?xml version="1.0" encoding="utf-8"?>
<!-- The probe (transpiler sample scene, CC0), in Mitsuba 3: a red, a green and a blue sphere on the +x, +y
     and +z axes over a grey floor, lit by a white environment, seen from a camera off every axis, so that a
     mirrored image, a swapped axis, a wrong field of view or a wrong light unit shows at once. The same scene
     by hand in pbrt-v4 (probe-v4.pbrt), pbrt-v3 (probe-v3.pbrt) and LuxCore (probe.cfg). -->
<scene version="3.0.0">
  <integrator type="path"><integer name="max_depth" value="4"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="50"/>
    <transform name="to_world"><lookat origin="5.5, 4, 7" target="0.3, 0.6, 0.2" up="0, 1, 0"/></transform>
    <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
    <film type="hdrfilm"><integer name="width" value="64"/><integer name="height" value="40"/>
      <rfilter type="box"/></film>
  </sensor>
  <emitter type="constant"><rgb name="radiance" value="1, 1, 1"/></emitter>
  <bsdf type="diffuse" id="red"><rgb name="reflectance" value="0.9, 0.05, 0.05"/></bsdf>
  <bsdf type="diffuse" id="green"><rgb name="reflectance" value="0.05, 0.9, 0.05"/></bsdf>
  <bsdf type="diffuse" id="blue"><rgb name="reflectance" value="0.05, 0.05, 0.9"/></bsdf>
  <bsdf type="diffuse" id="grey"><rgb name="reflectance" value="0.4, 0.4, 0.4"/></bsdf>
  <shape type="sphere"><point name="center" x="2" y="0.5" z="0"/><float name="radius" value="0.6"/><ref id="red"/></shape>
  <shape type="sphere"><point name="center" x="0" y="2" z="0"/><float name="radius" value="0.6"/><ref id="green"/></shape>
  <shape type="sphere"><point name="center" x="0" y="0.5" z="2"/><float name="radius" value="0.6"/><ref id="blue"/></shape>
  <shape type="rectangle"><transform name="to_world"><rotate x="1" angle="-90"/><scale value="4"/>
    <translate y="-0.1"/></transform><ref id="grey"/></shape>
</scene>
