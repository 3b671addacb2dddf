//! The WGSL sources of `shaders/`, and the modules composed from them.

/// `shaders/lighting.wgsl`: the equation's terms (no bindings).
pub const LIGHTING: &str = include_str!("../shaders/lighting.wgsl");
/// `shaders/shade.wgsl`: the whole equation over the bound lights.
pub const SHADE: &str = include_str!("../shaders/shade.wgsl");
/// `shaders/render.wgsl`: the vertex and fragment stages.
pub const RENDER: &str = include_str!("../shaders/render.wgsl");
/// `shaders/compare.wgsl`: a compute entry point evaluating `shade` for test cases.
pub const COMPARE: &str = include_str!("../shaders/compare.wgsl");

/// `shaders/lines.wgsl`: unlit, depth-tested lines (the axes).
pub const LINES: &str = include_str!("../shaders/lines.wgsl");
/// `shaders/line_quad.wgsl`: one-pixel lines as OpenGL draws them, as quads.
pub const LINE_QUAD: &str = include_str!("../shaders/line_quad.wgsl");

/// Every file of `shaders/` with its path, for validation.
pub const FILES: [(&str, &str); 6] = [
    ("shaders/lighting.wgsl", LIGHTING),
    ("shaders/shade.wgsl", SHADE),
    ("shaders/render.wgsl", RENDER),
    ("shaders/compare.wgsl", COMPARE),
    ("shaders/lines.wgsl", LINES),
    ("shaders/line_quad.wgsl", LINE_QUAD),
];

/// The modules wgpu compiles: each a list of files, concatenated in order.
pub const MODULES: [(&str, &[&str]); 4] = [
    ("lighting", &[LIGHTING]),
    ("render", &[LIGHTING, SHADE, LINE_QUAD, RENDER]),
    ("compare", &[LIGHTING, SHADE, COMPARE]),
    ("lines", &[LIGHTING, SHADE, LINE_QUAD, LINES]),
];

/// The lines module's source.
pub fn lines_source() -> String {
    [LIGHTING, SHADE, LINE_QUAD, LINES].concat()
}

/// The render module's source.
pub fn render_source() -> String {
    [LIGHTING, SHADE, LINE_QUAD, RENDER].concat()
}

/// The compare module's source.
pub fn compare_source() -> String {
    [LIGHTING, SHADE, COMPARE].concat()
}
