//! Reading a recording back (what the tests check of it).

use std::path::Path;

use anyhow::{Context, Result};

use super::sdk as rerun;

/// Calls `f` with every chunk of a recording (the layout's store included), in file order.
fn for_each_chunk(path: &Path, mut f: impl FnMut(&rerun::log::Chunk)) -> Result<()> {
    use rerun::external::re_log_encoding::DecoderApp;
    let file = std::fs::File::open(path).with_context(|| format!("opening {}", path.display()))?;
    for msg in DecoderApp::decode_lazy(std::io::BufReader::new(file)) {
        if let rerun::external::re_log_types::LogMsg::ArrowMsg(_, arrow) = msg? {
            f(&rerun::log::Chunk::from_arrow_msg(&arrow)?);
        }
    }
    Ok(())
}

/// (entity path, archetype or component name) of every chunk in a recording, with the number of
/// rows: what a test reads back.
pub fn read_back(path: &Path) -> Result<Vec<(String, String, usize)>> {
    let mut out = Vec::new();
    for_each_chunk(path, |chunk| {
        let entity = chunk.entity_path().to_string();
        for d in chunk.component_descriptors() {
            out.push((entity.clone(), d.to_string(), chunk.num_rows()));
        }
    })?;
    Ok(out)
}

/// The values of a scalar series (`plots/…`) of a recording, in the order logged.
pub fn read_scalars(path: &Path, entity: &str) -> Result<Vec<f64>> {
    let want = if entity.starts_with('/') { entity.to_string() } else { format!("/{entity}") };
    let mut out = Vec::new();
    for_each_chunk(path, |chunk| {
        if chunk.entity_path().to_string() == want {
            for values in chunk.iter_slices::<f64>("Scalars:scalars".into()) {
                out.extend_from_slice(values);
            }
        }
    })?;
    Ok(out)
}

/// Every string of a component (e.g. `ViewBlueprint:display_name`, `Ellipsoids3D:labels`,
/// `TextLog:text`) in a recording, with its entity path; the layout's store included.
pub fn read_texts(path: &Path, component: &'static str) -> Result<Vec<(String, String)>> {
    let mut out = Vec::new();
    for_each_chunk(path, |chunk| {
        let entity = chunk.entity_path().to_string();
        for texts in chunk.iter_slices::<String>(component.into()) {
            out.extend(texts.into_iter().map(|t| (entity.clone(), t.to_string())));
        }
    })?;
    Ok(out)
}
