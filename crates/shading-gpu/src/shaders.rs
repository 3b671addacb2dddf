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

/// The lighting module: the terms alone.
pub const LIGHTING_MODULE: &[&str] = &[LIGHTING];
/// The render module's files, in the order each needs the ones before it.
pub const RENDER_MODULE: &[&str] = &[LIGHTING, SHADE, LINE_QUAD, RENDER];
/// The compare module's files, in order.
pub const COMPARE_MODULE: &[&str] = &[LIGHTING, SHADE, COMPARE];
/// The lines module's files, in order.
pub const LINES_MODULE: &[&str] = &[LIGHTING, SHADE, LINE_QUAD, LINES];

/// The modules wgpu compiles, each declared once above: a list of files, concatenated in
/// order (the tests parse each module, so an order that leaves a name undeclared fails).
pub const MODULES: [(&str, &[&str]); 4] = [
    ("lighting", LIGHTING_MODULE),
    ("render", RENDER_MODULE),
    ("compare", COMPARE_MODULE),
    ("lines", LINES_MODULE),
];

/// The lines module's source.
#[must_use]
pub fn lines_source() -> String {
    LINES_MODULE.concat()
}

/// The render module's source.
#[must_use]
pub fn render_source() -> String {
    RENDER_MODULE.concat()
}

/// The compare module's source.
#[must_use]
pub fn compare_source() -> String {
    COMPARE_MODULE.concat()
}
