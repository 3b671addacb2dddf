// The lighting equation of SPEC §1 (documented in lighting-math's crate docs), in WGSL.
// Every function mirrors the one of the same name in lighting-math and keeps its behaviour
// at the extremes: WGSL's pow(0, 0) and normalize(vec3(0)) are undefined, so they are guarded.

const ATTENUATION_FLOOR: f32 = 1.0e-6;

struct Material {
    ka: vec3<f32>,
    shininess: f32,
    kd: vec3<f32>,
    _pad0: f32,
    ks: vec3<f32>,
    _pad1: f32,
    // E, added by the fragment stage (render.wgsl), after a texture.
    emission: vec3<f32>,
    _pad2: f32,
}

// Point and spot lights share one layout; a point light has cos_cutoff = -2 (never outside).
struct PositionalLight {
    position: vec3<f32>,
    kc: f32,
    ld: vec3<f32>,
    kl: f32,
    ls: vec3<f32>,
    kq: f32,
    direction: vec3<f32>,
    cos_cutoff: f32,
    cos_inner: f32,
    exponent: f32,
    _pad0: f32,
    _pad1: f32,
}

struct DirectionalLight {
    direction: vec3<f32>,
    _pad0: f32,
    ld: vec3<f32>,
    _pad1: f32,
    ls: vec3<f32>,
    _pad2: f32,
}

// x^a with x^0 = 1 for every x >= 0 (also 0^0), and 0 for x <= 0, a > 0.
fn power(x: f32, a: f32) -> f32 {
    if a == 0.0 {
        return 1.0;
    }
    if x > 0.0 {
        return pow(x, a);
    }
    return 0.0;
}

// The largest absolute component.
fn max_abs(v: vec3<f32>) -> f32 {
    let a = abs(v);
    return max(a.x, max(a.y, a.z));
}

// normalize(v), or `fallback` where v is zero or not finite; exact for lengths from 1e-30 to
// 1e30, where dot(v, v) would underflow or overflow.
fn safe_normalize(v: vec3<f32>, fallback: vec3<f32>) -> vec3<f32> {
    let m = max_abs(v);
    // m > 0 and finite (NaN fails the first test, infinity the second).
    if !(m > 0.0) || !(m <= 3.4e38) {
        return fallback;
    }
    let s = v / m;
    return s * inverseSqrt(dot(s, s));
}

// |v| without overflow or underflow of dot(v, v).
fn safe_length(v: vec3<f32>) -> f32 {
    let m = max_abs(v);
    if !(m > 0.0) || !(m <= 3.4e38) {
        return 0.0;
    }
    let s = v / m;
    return m * sqrt(dot(s, s));
}

// f_att = 1 / max(kc + kl d + kq d², floor); a zero coefficient's term is skipped (no 0·inf).
fn attenuation(d: f32, kc: f32, kl: f32, kq: f32) -> f32 {
    var denominator = kc;
    if kl > 0.0 {
        denominator = denominator + kl * d;
    }
    if kq > 0.0 {
        denominator = denominator + kq * d * d;
    }
    if denominator != denominator {
        return 0.0;
    }
    return 1.0 / max(denominator, ATTENUATION_FLOOR);
}

// f_spot for cosθ = dot(−l, s): 0 outside, else ramp · max(cosθ, 0)^exponent.
fn spot_factor(cos_theta: f32, cos_cutoff: f32, cos_inner: f32, exponent: f32) -> f32 {
    if !(cos_theta >= cos_cutoff) {
        return 0.0;
    }
    var ramp = 1.0;
    if cos_inner > cos_cutoff {
        ramp = clamp((cos_theta - cos_cutoff) / (cos_inner - cos_cutoff), 0.0, 1.0);
    }
    return ramp * power(max(cos_theta, 0.0), exponent);
}

// Kd ⊙ Ld · max(n·l, 0) + Ks ⊙ Ls · S, for unit n, l, v; S is zero where n·l <= 0.
// Each component at most the largest f32: sums and products of finite, non-negative terms
// that overflow come back finite, so no NaN (0 · ∞) can follow (lighting-math saturates alike).
fn saturate3(x: vec3<f32>) -> vec3<f32> {
    return min(x, vec3<f32>(3.40282347e38));
}

fn direct(m: Material, n: vec3<f32>, l: vec3<f32>, v: vec3<f32>, ld: vec3<f32>, ls: vec3<f32>,
          specular: bool, blinn: bool) -> vec3<f32> {
    let n_dot_l = dot(n, l);
    if !(n_dot_l > 0.0) {
        return vec3<f32>(0.0);
    }
    var result = saturate3(m.kd * ld) * n_dot_l;
    if specular {
        var cosine: f32;
        if blinn {
            let h = safe_normalize(l + v, vec3<f32>(0.0));
            cosine = dot(n, h);
        } else {
            cosine = dot(v, n * (2.0 * n_dot_l) - l);
        }
        result = saturate3(result + saturate3(m.ks * ls) * power(max(cosine, 0.0), m.shininess));
    }
    return result;
}

// The direction to a positional light and the distance; l = n where the light is at p.
fn to_light(position: vec3<f32>, p: vec3<f32>, n: vec3<f32>) -> vec4<f32> {
    let delta = position - p;
    let d = safe_length(delta);
    return vec4<f32>(safe_normalize(delta, n), d);
}
