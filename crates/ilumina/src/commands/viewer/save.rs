//! Saving what the viewer shows: screenshots and the scene file of the picture, never over an
//! existing file.

use std::path::{Path, PathBuf};

use scene::Scene;
use shading_cpu::ImageFormat;

use super::app::App;
use crate::{write_atomically, write_image};

/// `path`, or where it exists, the first of `stem-1.ext`, `stem-2.ext`, … that does not: a
/// save never overwrites a file.
fn unused(path: PathBuf) -> PathBuf {
    if !path.exists() {
        return path;
    }
    let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let extension = path.extension().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    (1..)
        .map(|n| path.with_file_name(format!("{stem}-{n}.{extension}")))
        .find(|p| !p.exists())
        .unwrap_or(path)
}

/// `ilumina-SECONDS.EXTENSION` in the working folder, not yet taken.
fn default_name(extension: &str) -> PathBuf {
    let seconds =
        std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_secs());
    unused(PathBuf::from(format!("ilumina-{seconds}.{extension}")))
}

impl App {
    /// S or the panel's button: a screenshot where `--screenshot` says, else a new file.
    pub(super) fn screenshot(&mut self, scene: &Scene) {
        let path = self.options.screenshot.clone().unwrap_or_else(|| default_name("png"));
        if let Err(e) = self.save(scene, &path) {
            self.message = format!("cannot save the screenshot: {e}");
            crate::complain(&format!("warning: {}", crate::bounded(&self.message)));
        }
    }

    /// Renders `scene` as the window shows it (without the gizmos) and saves it to `path` (PNG).
    pub(super) fn save(&mut self, scene: &Scene, path: &Path) -> Result<(), String> {
        let image = match self.presenter.as_mut() {
            Some(presenter) => presenter.render(scene)?,
            None => return Err("no window".into()),
        };
        write_image(&image, path, ImageFormat::Png, scene.output.srgb).map_err(|f| f.message)?;
        self.message = format!("wrote {}", path.display());
        let _ = crate::say(format_args!("wrote {} after {} frames", crate::shown_path(path), self.frames));
        Ok(())
    }

    /// The panel's "Save scene": the scene file of what the picture shows.
    pub(super) fn save_scene(&mut self, width: u32, height: u32) {
        let path = match &self.options.save_scene {
            Some(path) => path.clone(),
            None => default_name("toml"),
        };
        let text = format!(
            "# Saved by ilumina's viewer: `render {}` draws the picture it showed.\n{}",
            path.display(),
            self.view.scene_file(width, height).to_toml()
        );
        let written = write_atomically(&path, |writer| {
            use std::io::Write;
            writer.write_all(text.as_bytes()).map_err(image::ImageError::IoError)
        });
        match written {
            Ok(()) => {
                self.message = format!("wrote {}", path.display());
                let _ = crate::say(format_args!("wrote the scene {}", crate::shown_path(&path)));
            }
            Err(e) => {
                self.message = format!("cannot save the scene: {}", e.message);
                crate::complain(&format!("warning: {}", crate::bounded(&self.message)));
            }
        }
    }
}
