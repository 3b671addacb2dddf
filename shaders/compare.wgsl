// Evaluates the WGSL `shade` for a list of cases, so that tests can compare it with
// lighting-math in f32. Needs lighting.wgsl and shade.wgsl before it.

struct Case {
    material: Material,
    point: vec3<f32>,
    _pad0: f32,
    normal: vec3<f32>,
    _pad1: f32,
    color: vec3<f32>,
    _pad2: f32,
}

@group(1) @binding(0) var<storage, read> cases: array<Case>;
@group(1) @binding(1) var<storage, read_write> results: array<vec4<f32>>;

@compute @workgroup_size(64)
fn cs_main(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if i >= arrayLength(&cases) {
        return;
    }
    let c = cases[i];
    results[i] = vec4<f32>(shade(c.material, c.point, c.normal, c.color), 1.0);
}
