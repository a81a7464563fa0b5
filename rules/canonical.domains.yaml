# Domains of canonical parameters (issue 7 item 3: "outside its domain the value is clamped with a report
# entry, never NaN or inf"). The importer applies this table to every canonical parameter a rule sets
# from a source file, after the rule's own converter, so that a value no converter looked at (a plain
# rename such as pbrt's coneangle -> cutoff_angle) is still kept inside what every target can render.
#
#   <class>: {<canonical type or "*">: {<param>: bounds}}
#   bounds: min / max   clamp into [min, max] (inclusive);
#           above: X, otherwise: Y   a value <= X becomes Y (an open lower end with no nearest value);
#           why   the reason the report gives, with the renderer source that sets the bound.
# Numbers, numeric lists and {"rgb": [...]} colours are clamped elementwise; textures and named spectra
# pass unchanged (their values are not known here).
material:
  "*":
    int_ior: {above: 0, otherwise: 1, why: "an IOR <= 0 has no interface to render: taken as 1, as pbrt-v4 does with a zero eta (src/pbrt/materials.h DielectricMaterial); Mitsuba 3 refuses a negative one (src/bsdfs/dielectric.cpp)"}
    ext_ior: {above: 0, otherwise: 1, why: "an IOR <= 0 has no interface to render: taken as 1, as pbrt-v4 does with a zero eta (src/pbrt/materials.h); Mitsuba 3 refuses a negative one (src/bsdfs/dielectric.cpp)"}
    alpha: {min: 0, why: "a negative microfacet alpha has no distribution (its square would hide the sign)"}
    alpha_u: {min: 0, why: "a negative microfacet alpha has no distribution (its square would hide the sign)"}
    alpha_v: {min: 0, why: "a negative microfacet alpha has no distribution (its square would hide the sign)"}
    g: {min: -0.999999, max: 0.999999, why: "the Henyey-Greenstein g must lie in (-1, 1): at +-1 the phase function is a delta pbrt divides by zero for, and Mitsuba 3 refuses it (src/phase/hg.cpp)"}
  # eta is an IOR only for these; a conductor's eta is a spectrum where 0 (with k 1) is a perfect mirror
  uber:
    eta: &eta {above: 0, otherwise: 1, why: "an IOR <= 0 has no interface to render: taken as 1 (pbrt-v4 src/pbrt/materials.h)"}
  hair:
    eta: *eta
  subsurface:
    eta: *eta
medium:
  "*":
    sigma_a: {min: 0, why: "a negative absorption coefficient makes transmittance exceed 1 (exp(+x)): no renderer's medium is defined there"}
    sigma_s: {min: 0, why: "a negative scattering coefficient makes transmittance exceed 1 (exp(+x)): no renderer's medium is defined there"}
    g: {min: -0.999999, max: 0.999999, why: "the Henyey-Greenstein g must lie in (-1, 1): at +-1 the phase function is a delta pbrt divides by zero for, and Mitsuba 3 refuses it (src/phase/hg.cpp)"}
light:
  spot:
    cutoff_angle: {min: 0, max: 180, why: "a spot cone half-angle lies in [0, 180] degrees"}
    beam_width: {min: 0, max: 180, why: "a spot cone half-angle lies in [0, 180] degrees"}
integrator:
  "*":
    max_bounces: {min: -1, why: "a depth below -1 counts no bounces; pbrt-v4 renders it unlimited (src/pbrt/cpu/integrators.cpp: depth++ == maxDepth never matches), Mitsuba 3 refuses it: -1 (unlimited)"}
sampler:
  "*":
    sample_count: {min: 1, why: "a sampler takes at least one sample per pixel (pbrt-v4 and Mitsuba 3 render nothing with 0)"}
film:
  "*":
    width: {min: 1, why: "an image is at least one pixel wide"}
    height: {min: 1, why: "an image is at least one pixel high"}
