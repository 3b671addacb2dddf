// The whole equation over the scene's lights, with only the terms a scene needs: the override
// constants below are set per pipeline from the scene's light summary (or GENERIC = true for
// one pipeline that reads the counts at run time and evaluates every term).
// Needs lighting.wgsl before it.

override POINT_COUNT: u32 = 0u;
override SPOT_COUNT: u32 = 0u;
override DIRECTIONAL_COUNT: u32 = 0u;
override SPECULAR: bool = true;
override BLINN: bool = false;
override ATTENUATION: bool = true;
override GENERIC: bool = false;
// GL_LIGHT_MODEL_LOCAL_VIEWER = GL_FALSE: one v, frame.view_direction (n where it is zero).
override INFINITE_VIEWER: bool = false;

struct Frame {
    view_projection: mat4x4<f32>,
    eye: vec3<f32>,
    _pad0: f32,
    // Σ La over every light.
    ambient: vec3<f32>,
    _pad1: f32,
    // Run-time light counts for the generic pipeline: points, spots, directionals.
    counts: vec4<u32>,
    // Width and height of the target in pixels (for one-pixel lines), unused, unused.
    viewport: vec4<f32>,
    // The view ray through pixel position p (pixels, centres at +0.5) is
    // ray_start + p.x · ray_across + p.y · ray_down (for objects shaded from the eye).
    ray_start: vec4<f32>,
    ray_across: vec4<f32>,
    ray_down: vec4<f32>,
    // The infinite viewer's v (xyz), zero where the camera gives none.
    view_direction: vec4<f32>,
}

@group(0) @binding(0) var<uniform> frame: Frame;
// Point lights first, then spots.
@group(0) @binding(1) var<storage, read> positional: array<PositionalLight>;
@group(0) @binding(2) var<storage, read> directionals: array<DirectionalLight>;

fn point_count() -> u32 {
    if GENERIC { return frame.counts.x; }
    return POINT_COUNT;
}
fn spot_count() -> u32 {
    if GENERIC { return frame.counts.y; }
    return SPOT_COUNT;
}
fn directional_count() -> u32 {
    if GENERIC { return frame.counts.z; }
    return DIRECTIONAL_COUNT;
}

// I − E = C ⊙ (Ka ⊙ ΣLa + Σ f_att · f_spot · (Kd ⊙ Ld · max(n·l, 0) + Ks ⊙ Ls · S)); the
// fragment stage adds E (after a texture). A zero or non-finite normal gives ambient only;
// the eye at p gives v = n.
fn shade(m: Material, p: vec3<f32>, normal: vec3<f32>, c: vec3<f32>) -> vec3<f32> {
    let ambient = saturate3(m.ka * frame.ambient);
    let n = safe_normalize(normal, vec3<f32>(0.0));
    if all(n == vec3<f32>(0.0)) {
        return saturate3(c * ambient);
    }
    let specular = SPECULAR || GENERIC;
    let attenuated = ATTENUATION || GENERIC;
    var v = n;
    if specular {
        if INFINITE_VIEWER {
            v = safe_normalize(frame.view_direction.xyz, n);
        } else {
            v = safe_normalize(frame.eye - p, n);
        }
    }
    var sum = ambient;
    let points = point_count();
    for (var i = 0u; i < points; i = i + 1u) {
        let light = positional[i];
        let ld = to_light(light.position, p, n);
        var f = 1.0;
        if attenuated {
            f = attenuation(ld.w, light.kc, light.kl, light.kq);
        }
        sum = saturate3(sum + saturate3(direct(m, n, ld.xyz, v, light.ld, light.ls, specular, BLINN) * f));
    }
    let spots = spot_count();
    for (var i = 0u; i < spots; i = i + 1u) {
        let light = positional[points + i];
        let ld = to_light(light.position, p, n);
        let spot = spot_factor(-dot(ld.xyz, light.direction), light.cos_cutoff, light.cos_inner, light.exponent);
        if spot > 0.0 {
            var f = 1.0;
            if attenuated {
                f = attenuation(ld.w, light.kc, light.kl, light.kq);
            }
            sum = saturate3(sum + saturate3(direct(m, n, ld.xyz, v, light.ld, light.ls, specular, BLINN) * (f * spot)));
        }
    }
    let suns = directional_count();
    for (var i = 0u; i < suns; i = i + 1u) {
        let light = directionals[i];
        sum = saturate3(sum + direct(m, n, -light.direction, v, light.ld, light.ls, specular, BLINN));
    }
    return saturate3(c * sum);
}
