//! The side panel (egui): every parameter of the lighting equation live, as the scene file
//! spells it (lights: type, position or direction, La/Ld/Ls, attenuation, cone; objects:
//! Ka, Kd, Ks, α and shading model; the specular model, sRGB), the term shown, the frame time,
//! and buttons that save a screenshot or the scene. Each edit goes through the scene loader's
//! own checks ([`Document::refresh`](super::view::Document::refresh)).

use std::collections::BTreeMap;

use egui::{Color32, Rect, Response, Ui};
use lighting_math::SpecularModel;
use scene::file::{LightFile, MaterialFile};
use scene::{Choice, Shading};

use super::view::{Term, View, KEY_HELP};

/// The panel's width in points.
pub const PANEL_WIDTH: f32 = 300.0;

/// What happened in the panel this frame.
#[derive(Default)]
pub struct Actions {
    /// Save the scene as a scene file.
    pub save_scene: bool,
    /// Save a screenshot.
    pub screenshot: bool,
}

/// What the panel shows about the last frame.
pub struct Status {
    /// The last frame's time, milliseconds.
    pub milliseconds: f64,
    /// Where it went: the picture, the panel and the present, milliseconds.
    pub breakdown: [f64; 3],
    /// The last pixel clicked, explained (`ilumina::probe`), or empty.
    pub probe: String,
    /// The renderer that drew it (the adapter's name, or CPU).
    pub backend: String,
    /// Whether a GPU is there to switch to.
    pub gpu_available: bool,
    /// The last message (a file saved, or why not).
    pub message: String,
}

/// Where the panel's named widgets are, in points (for the window tests, which click them).
pub type Layout = BTreeMap<String, Rect>;

/// Draws the panel's contents into `ui` and applies its edits to `view`.
pub fn show(
    ui: &mut Ui,
    view: &mut View,
    status: &Status,
    use_cpu: &mut bool,
    layout: &mut Layout,
) -> Actions {
    let mut actions = Actions::default();
    ui.heading("ilumina");
    ui.label(format!("{:.1} ms a frame", status.milliseconds));
    let [picture, panel, present] = status.breakdown;
    ui.label(
        egui::RichText::new(format!("picture {picture:.1}, panel {panel:.1}, present {present:.1} ms"))
            .small(),
    );
    ui.add(egui::Label::new(egui::RichText::new(&status.backend).small()).truncate());
    ui.horizontal(|ui| {
        ui.label("renderer");
        ui.add_enabled_ui(status.gpu_available, |ui| ui.radio_value(use_cpu, false, "GPU"));
        ui.radio_value(use_cpu, true, "CPU");
    });
    ui.horizontal(|ui| {
        let save = ui.button("Save scene…");
        layout.insert("save scene".into(), save.rect);
        actions.save_scene = save.clicked();
        let shot = ui.button("Screenshot");
        layout.insert("screenshot".into(), shot.rect);
        actions.screenshot = shot.clicked();
    });
    if !status.message.is_empty() {
        ui.label(&status.message);
    }
    ui.separator();
    egui::ScrollArea::vertical().show(ui, |ui| {
        let before =
            (view.shading, view.specular, view.viewer, view.srgb, view.wireframe, view.axes, view.term);
        egui::Grid::new("switches").num_columns(2).show(ui, |ui| {
            ui.label("shading");
            choice(ui, "shading", &mut view.shading, Shading::EVERY.iter().map(|&s| (s, s.name())));
            ui.end_row();
            ui.label("specular");
            let models = SpecularModel::ALL;
            choice(ui, "specular", &mut view.specular, models.iter().map(|&s| (s, s.name())));
            ui.end_row();
            ui.label("viewer");
            let viewers = lighting_math::Viewer::EVERY;
            choice(ui, "viewer", &mut view.viewer, viewers.iter().map(|&v| (v, v.name())));
            ui.end_row();
            ui.label("terms");
            choice(ui, "terms", &mut view.term, Term::EVERY.iter().map(|&t| (t, t.label())));
            ui.end_row();
        });
        ui.horizontal_wrapped(|ui| {
            let srgb = ui.checkbox(&mut view.srgb, "sRGB");
            layout.insert("srgb".into(), srgb.rect);
            ui.checkbox(&mut view.wireframe, "wireframe");
            ui.checkbox(&mut view.axes, "axes");
            ui.checkbox(&mut view.gizmos, "light gizmos");
        });
        if before
            != (view.shading, view.specular, view.viewer, view.srgb, view.wireframe, view.axes, view.term)
        {
            view.changed = true;
        }
        let mut edited = false;
        egui::CollapsingHeader::new("Lights").default_open(true).show(ui, |ui| {
            edited |= lights(ui, view, layout);
        });
        egui::CollapsingHeader::new("Objects").default_open(true).show(ui, |ui| {
            edited |= objects(ui, view, layout);
        });
        if edited {
            view.document_mut().refresh();
        }
        if let Some(error) = &view.document().error {
            ui.colored_label(Color32::from_rgb(220, 60, 60), error);
        }
        if !status.probe.is_empty() {
            egui::CollapsingHeader::new("Pixel (click the picture)").default_open(true).show(ui, |ui| {
                ui.add(egui::Label::new(egui::RichText::new(&status.probe).monospace().small()).wrap());
            });
        }
        egui::CollapsingHeader::new("Keys (H)").default_open(false).show(ui, |ui| {
            ui.monospace(KEY_HELP);
        });
    });
    actions
}

/// A combo box of `values` for `current`.
fn choice<T: PartialEq + Copy>(
    ui: &mut Ui,
    id: &str,
    current: &mut T,
    values: impl Iterator<Item = (T, &'static str)> + Clone,
) {
    let selected = values.clone().find(|(v, _)| v == current).map_or("", |(_, name)| name);
    egui::ComboBox::from_id_salt(id).selected_text(selected).show_ui(ui, |ui| {
        for (value, name) in values {
            ui.selectable_value(current, value, name);
        }
    });
}

/// Three drag values editing `value` (shown as `default` while absent); records the first
/// one's place as `"{name} x"`. Returns whether it changed.
fn vector(
    ui: &mut Ui,
    layout: &mut Layout,
    name: &str,
    value: &mut Option<[f64; 3]>,
    default: [f64; 3],
    speed: f64,
    range: std::ops::RangeInclusive<f64>,
) -> bool {
    let mut v = value.unwrap_or(default);
    let mut changed = false;
    ui.label(shown(name));
    ui.horizontal(|ui| {
        for (i, component) in v.iter_mut().enumerate() {
            let response: Response =
                ui.add(egui::DragValue::new(component).speed(speed).range(range.clone()).max_decimals(4));
            if i == 0 {
                layout.insert(format!("{name} x"), response.rect);
            }
            changed |= response.changed();
        }
    });
    ui.end_row();
    if changed {
        *value = Some(v);
    }
    changed
}

/// One number, as [`vector`].
fn number(
    ui: &mut Ui,
    layout: &mut Layout,
    name: &str,
    value: &mut Option<f64>,
    default: f64,
    speed: f64,
    range: std::ops::RangeInclusive<f64>,
) -> bool {
    let mut v = value.unwrap_or(default);
    ui.label(shown(name));
    let response = ui.add(egui::DragValue::new(&mut v).speed(speed).range(range).max_decimals(4));
    layout.insert(name.to_string(), response.rect);
    ui.end_row();
    if response.changed() {
        *value = Some(v);
    }
    response.changed()
}

/// A widget's label: its layout name less the `light N ` or `object N ` in front.
fn shown(name: &str) -> &str {
    name.splitn(3, ' ').nth(2).unwrap_or(name)
}

/// The kinds of light, as the scene file spells them.
const KINDS: [&str; 4] = ["ambient", "point", "directional", "spot"];

/// A light of `kind` with no other key set.
fn bare(kind: &str) -> LightFile {
    LightFile {
        kind: kind.to_string(),
        color: None,
        position: None,
        direction: None,
        ambient: None,
        diffuse: None,
        specular: None,
        attenuation: None,
        cutoff: None,
        inner: None,
        exponent: None,
    }
}

/// `light` turned into a light of `kind`: the keys it keeps, the required ones given values,
/// the ones the kind does not take removed (the loader would reject them).
fn retype(light: &mut LightFile, kind: &str) {
    let old = std::mem::replace(light, bare(kind));
    match kind {
        "ambient" => light.color = old.color.or(old.ambient).or(Some([0.2; 3])),
        _ => {
            light.ambient = old.ambient;
            light.diffuse = old.diffuse;
            light.specular = old.specular;
            if kind != "directional" {
                light.position = old.position.or(Some([0.0, 0.0, 5.0]));
                light.attenuation = old.attenuation;
            }
            if kind != "point" {
                light.direction = old.direction.or(Some([0.0, 0.0, -1.0]));
            }
            if kind == "spot" {
                light.cutoff = old.cutoff.or(Some(30.0));
                light.inner = old.inner;
                light.exponent = old.exponent;
            }
        }
    }
}

/// The document's own lights (those of mesh files are listed, not edited); returns whether
/// one changed.
fn lights(ui: &mut Ui, view: &mut View, layout: &mut Layout) -> bool {
    let mut changed = false;
    let document = &mut view.documents[view.current];
    let mut remove = None;
    for (i, light) in document.file.lights.iter_mut().enumerate() {
        let n = i + 1;
        egui::CollapsingHeader::new(format!("light {n}: {}", light.kind))
            .id_salt(("light", i))
            .default_open(i == 0)
            .show(ui, |ui| {
                let mut kind = light.kind.clone();
                egui::ComboBox::from_id_salt(("kind", i)).selected_text(&kind).show_ui(ui, |ui| {
                    for k in KINDS {
                        ui.selectable_value(&mut kind, k.to_string(), k);
                    }
                });
                if kind != light.kind {
                    retype(light, &kind);
                    changed = true;
                }
                egui::Grid::new(("light grid", i)).num_columns(2).show(ui, |ui| {
                    let colour = 0.0..=10.0;
                    let anywhere = -1e4..=1e4;
                    let name = |key: &str| format!("light {n} {key}");
                    match light.kind.as_str() {
                        "ambient" => {
                            changed |=
                                vector(ui, layout, &name("La"), &mut light.color, [1.0; 3], 0.01, colour);
                        }
                        kind => {
                            if kind != "directional" {
                                changed |= vector(
                                    ui,
                                    layout,
                                    &name("position"),
                                    &mut light.position,
                                    [0.0; 3],
                                    0.05,
                                    anywhere.clone(),
                                );
                            }
                            if kind != "point" {
                                changed |= vector(
                                    ui,
                                    layout,
                                    &name("direction"),
                                    &mut light.direction,
                                    [0.0, 0.0, -1.0],
                                    0.01,
                                    anywhere,
                                );
                            }
                            changed |= vector(
                                ui,
                                layout,
                                &name("La"),
                                &mut light.ambient,
                                [0.0; 3],
                                0.01,
                                colour.clone(),
                            );
                            changed |= vector(
                                ui,
                                layout,
                                &name("Ld"),
                                &mut light.diffuse,
                                [1.0; 3],
                                0.01,
                                colour.clone(),
                            );
                            changed |=
                                vector(ui, layout, &name("Ls"), &mut light.specular, [1.0; 3], 0.01, colour);
                            if kind != "directional" {
                                changed |= vector(
                                    ui,
                                    layout,
                                    &name("kc kl kq"),
                                    &mut light.attenuation,
                                    [1.0, 0.0, 0.0],
                                    0.001,
                                    0.0..=100.0,
                                );
                            }
                            if kind == "spot" {
                                let cutoff = light.cutoff.unwrap_or(30.0);
                                changed |= number(
                                    ui,
                                    layout,
                                    &name("cutoff°"),
                                    &mut light.cutoff,
                                    30.0,
                                    0.2,
                                    0.0..=90.0,
                                );
                                changed |= number(
                                    ui,
                                    layout,
                                    &name("inner°"),
                                    &mut light.inner,
                                    cutoff,
                                    0.2,
                                    0.0..=90.0,
                                );
                                changed |= number(
                                    ui,
                                    layout,
                                    &name("exponent"),
                                    &mut light.exponent,
                                    0.0,
                                    0.1,
                                    0.0..=1000.0,
                                );
                            }
                        }
                    }
                });
                if ui.small_button("remove").clicked() {
                    remove = Some(i);
                }
            });
    }
    if let Some(i) = remove {
        document.file.lights.remove(i);
        changed = true;
    }
    ui.horizontal(|ui| {
        for kind in KINDS {
            if ui.small_button(format!("+ {kind}")).clicked() {
                let mut light = bare(kind);
                retype(&mut light, kind);
                document.file.lights.push(light);
                changed = true;
            }
        }
    });
    let from_meshes = document.live.lights.len().saturating_sub(document.file.lights.len());
    if from_meshes > 0 {
        ui.label(format!("and {from_meshes} from the mesh files (edit them there)"));
    }
    changed
}

/// Each object's material (as overrides of the file's, shown with the loaded values) and
/// shading model; returns whether one changed.
fn objects(ui: &mut Ui, view: &mut View, layout: &mut Layout) -> bool {
    let mut changed = false;
    let document = &mut view.documents[view.current];
    for (i, (raw, object)) in document.file.objects.iter_mut().zip(&document.live.objects).enumerate() {
        let n = i + 1;
        egui::CollapsingHeader::new(format!("object {n}: {}", raw.mesh))
            .id_salt(("object", i))
            .default_open(i == 0)
            .show(ui, |ui| {
                let mut shading = raw.shading.clone();
                let label = shading.clone().unwrap_or_else(|| "the scene's".into());
                egui::ComboBox::from_id_salt(("object shading", i)).selected_text(label).show_ui(ui, |ui| {
                    ui.selectable_value(&mut shading, None, "the scene's");
                    for s in Shading::EVERY {
                        ui.selectable_value(&mut shading, Some(s.name().to_string()), s.name());
                    }
                });
                if shading != raw.shading {
                    raw.shading = shading;
                    changed = true;
                }
                let Some(part) = object.parts.first() else { return };
                let m = part.material;
                if object.parts.len() > 1 {
                    ui.label(format!("{} materials: an edit sets the key for all", object.parts.len()));
                }
                let overrides = raw.material.get_or_insert_with(MaterialFile::default);
                let array = |v: glam::Vec3| v.as_dvec3().to_array();
                let name = |key: &str| format!("object {n} {key}");
                let mut edited = false;
                egui::Grid::new(("material grid", i)).num_columns(2).show(ui, |ui| {
                    edited |=
                        vector(ui, layout, &name("Ka"), &mut overrides.ambient, array(m.ka), 0.01, 0.0..=1.0);
                    edited |=
                        vector(ui, layout, &name("Kd"), &mut overrides.diffuse, array(m.kd), 0.01, 0.0..=1.0);
                    edited |= vector(
                        ui,
                        layout,
                        &name("Ks"),
                        &mut overrides.specular,
                        array(m.ks),
                        0.01,
                        0.0..=1.0,
                    );
                    edited |= number(
                        ui,
                        layout,
                        &name("α"),
                        &mut overrides.shininess,
                        m.shininess as f64,
                        0.5,
                        0.0..=1e6,
                    );
                    edited |= vector(
                        ui,
                        layout,
                        &name("E"),
                        &mut overrides.emission,
                        array(m.emission),
                        0.01,
                        0.0..=1e6,
                    );
                });
                let mut two_sided = overrides.two_sided.unwrap_or(m.two_sided);
                let check = ui.checkbox(&mut two_sided, "two-sided (back faces lit with −n)");
                layout.insert(name("two-sided"), check.rect);
                if check.changed() {
                    overrides.two_sided = Some(two_sided);
                    edited = true;
                }
                if *overrides == MaterialFile::default() && !edited {
                    raw.material = None;
                }
                changed |= edited;
            });
    }
    changed
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn retyping_a_light_gives_a_light_the_loader_accepts() {
        let path = std::path::Path::new("panel.toml");
        let mut light = LightFile {
            kind: "spot".into(),
            color: None,
            position: Some([1.0, 2.0, 3.0]),
            direction: Some([0.0, -1.0, 0.0]),
            ambient: Some([0.1; 3]),
            diffuse: None,
            specular: None,
            attenuation: Some([1.0, 0.1, 0.0]),
            cutoff: Some(20.0),
            inner: Some(10.0),
            exponent: Some(2.0),
        };
        for kind in ["point", "directional", "ambient", "spot", "directional", "point", "spot", "ambient"] {
            retype(&mut light, kind);
            assert_eq!(light.kind, kind);
            light.resolve(path, "lights[0]").unwrap_or_else(|e| panic!("{kind}: {e}"));
        }
    }
}
