<?xml version="1.0" encoding="utf-8"?>
<!-- A Cornell box of our own (transpiler sample scene, CC0), in Mitsuba 0.6:
     diffuse walls as rectangles, a rough gold conductor and a glass sphere,
     a rough plastic cube, a ceiling area light. -->
<scene version="0.6.0">
	<integrator type="path">
		<integer name="maxDepth" value="9"/>
	</integrator>
	<sensor type="perspective">
		<float name="fov" value="39.3"/>
		<transform name="toWorld">
			<lookat origin="0, 1, 3.8" target="0, 1, 0" up="0, 1, 0"/>
		</transform>
		<sampler type="independent">
			<integer name="sampleCount" value="64"/>
		</sampler>
		<film type="hdrfilm">
			<integer name="width" value="400"/>
			<integer name="height" value="400"/>
			<rfilter type="gaussian"/>
		</film>
	</sensor>

	<bsdf type="twosided" id="white">
		<bsdf type="diffuse"><rgb name="reflectance" value="0.73, 0.73, 0.73"/></bsdf>
	</bsdf>
	<bsdf type="twosided" id="red">
		<bsdf type="diffuse"><rgb name="reflectance" value="0.63, 0.065, 0.05"/></bsdf>
	</bsdf>
	<bsdf type="twosided" id="green">
		<bsdf type="diffuse"><rgb name="reflectance" value="0.14, 0.45, 0.091"/></bsdf>
	</bsdf>
	<bsdf type="roughconductor" id="gold">
		<string name="material" value="Au"/>
		<string name="distribution" value="ggx"/>
		<float name="alpha" value="0.1"/>
	</bsdf>
	<bsdf type="dielectric" id="glass">
		<float name="intIOR" value="1.5"/>
		<float name="extIOR" value="1.0"/>
	</bsdf>
	<bsdf type="roughplastic" id="plastic">
		<rgb name="diffuseReflectance" value="0.1, 0.2, 0.5"/>
		<float name="alpha" value="0.05"/>
		<string name="distribution" value="ggx"/>
	</bsdf>

	<!-- floor, ceiling, back, left, right: Mitsuba rectangles span [-1,1]^2 with normal +z -->
	<shape type="rectangle">
		<transform name="toWorld"><rotate x="1" angle="-90"/></transform>
		<ref id="white"/>
	</shape>
	<shape type="rectangle">
		<transform name="toWorld"><rotate x="1" angle="90"/><translate y="2"/></transform>
		<ref id="white"/>
	</shape>
	<shape type="rectangle">
		<transform name="toWorld"><translate y="1" z="-1"/></transform>
		<ref id="white"/>
	</shape>
	<shape type="rectangle">
		<transform name="toWorld"><rotate y="1" angle="90"/><translate x="-1" y="1"/></transform>
		<ref id="red"/>
	</shape>
	<shape type="rectangle">
		<transform name="toWorld"><rotate y="1" angle="-90"/><translate x="1" y="1"/></transform>
		<ref id="green"/>
	</shape>

	<shape type="sphere">
		<point name="center" x="-0.45" y="0.3" z="-0.3"/>
		<float name="radius" value="0.3"/>
		<ref id="gold"/>
	</shape>
	<shape type="sphere">
		<point name="center" x="0.45" y="0.3" z="0.25"/>
		<float name="radius" value="0.3"/>
		<ref id="glass"/>
	</shape>
	<shape type="cube">
		<transform name="toWorld">
			<scale x="0.25" y="0.3" z="0.25"/>
			<rotate y="1" angle="20"/>
			<translate x="0.3" y="0.3" z="-0.45"/>
		</transform>
		<ref id="plastic"/>
	</shape>

	<shape type="rectangle">
		<transform name="toWorld"><scale value="0.25"/><rotate x="1" angle="90"/><translate y="1.99"/></transform>
		<ref id="white"/>
		<emitter type="area"><rgb name="radiance" value="17, 12, 4"/></emitter>
	</shape>
</scene>
