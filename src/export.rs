//! Writing samples as `.npy` (float32, shape (N,) or (N, d)) or `.csv`.

use npyz::WriterBuilder;
use std::io::Write;
use std::path::Path;

#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    #[error("cannot tell the format of {0}: name it .npy or .csv")]
    UnknownFormat(String),
    #[error("cannot write {path}")]
    Create { path: String, source: std::io::Error },
    #[error("writing {path}")]
    Write { path: String, source: std::io::Error },
    #[error("sample {index} is {sample:?}: not finite, so {path} is not written")]
    NonFinite { index: u64, sample: Vec<f32>, path: String },
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Npy,
    Csv,
}

impl Format {
    pub fn from_path(path: &Path) -> Result<Format, ExportError> {
        match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
            Some("npy") => Ok(Format::Npy),
            Some("csv") => Ok(Format::Csv),
            _ => Err(ExportError::UnknownFormat(path.display().to_string())),
        }
    }
}

/// Streams samples to a file, batch by batch.
/// Writes samples to a hidden file beside the destination and renames it there on
/// `finish`; dropped unfinished (an error on the way), it removes what it wrote.
pub struct SampleWriter {
    inner: Option<Inner>,
    dims: usize,
    path: std::path::PathBuf,
    partial: std::path::PathBuf,
    written: u64,
}

impl Drop for SampleWriter {
    fn drop(&mut self) {
        if self.inner.is_some() {
            let _ = std::fs::remove_file(&self.partial);
        }
    }
}

enum Inner {
    Npy(npyz::NpyWriter<f32, std::io::BufWriter<std::fs::File>>),
    Csv(std::io::BufWriter<std::fs::File>),
}

impl SampleWriter {
    pub fn create(path: &Path, n: u64, dims: usize) -> Result<SampleWriter, ExportError> {
        let format = Format::from_path(path)?;
        let partial = crate::figure::render::partial_path(path);
        let cannot = |source| ExportError::Create { path: path.display().to_string(), source };
        let file = std::fs::File::create(&partial).map_err(cannot)?;
        let out = std::io::BufWriter::new(file);
        let inner = match format {
            Format::Npy => {
                let shape: Vec<u64> = if dims == 1 { vec![n] } else { vec![n, dims as u64] };
                Inner::Npy(
                    npyz::WriteOptions::<f32>::new()
                        .default_dtype()
                        .shape(&shape)
                        .writer(out)
                        .begin_nd()
                        .map_err(cannot)?,
                )
            }
            Format::Csv => {
                let mut out = out;
                let names = ["x", "y", "z"];
                writeln!(out, "{}", names[..dims].join(",")).map_err(cannot)?;
                Inner::Csv(out)
            }
        };
        Ok(SampleWriter { inner: Some(inner), dims, path: path.to_path_buf(), partial, written: 0 })
    }

    /// Appends samples, keeping the first `dims` components of each; a sample that is not
    /// finite is an error (nothing is written).
    pub fn write(&mut self, samples: &[[f32; 4]]) -> Result<(), ExportError> {
        if let Some(k) = samples.iter().position(|s| s[..self.dims].iter().any(|x| !x.is_finite())) {
            return Err(ExportError::NonFinite {
                index: self.written + k as u64,
                sample: samples[k][..self.dims].to_vec(),
                path: self.path.display().to_string(),
            });
        }
        self.written += samples.len() as u64;
        let path = self.path.display().to_string();
        let ctx = |source| ExportError::Write { path: path.clone(), source };
        match self.inner.as_mut().expect("not finished") {
            Inner::Npy(w) => {
                for s in samples {
                    w.extend(s[..self.dims].iter().copied()).map_err(ctx)?;
                }
            }
            Inner::Csv(w) => {
                for s in samples {
                    let cells: Vec<String> = s[..self.dims].iter().map(|x| x.to_string()).collect();
                    writeln!(w, "{}", cells.join(",")).map_err(ctx)?;
                }
            }
        }
        Ok(())
    }

    pub fn finish(mut self) -> Result<(), ExportError> {
        let path = self.path.display().to_string();
        let failed = |source| ExportError::Write { path: path.clone(), source };
        match self.inner.as_mut().expect("not finished") {
            Inner::Npy(_) => {
                let Some(Inner::Npy(w)) = self.inner.take() else { unreachable!("matched above") };
                if let Err(e) = w.finish() {
                    let _ = std::fs::remove_file(&self.partial);
                    return Err(failed(e));
                }
            }
            Inner::Csv(w) => {
                w.flush().map_err(failed)?;
                self.inner = None;
            }
        }
        std::fs::rename(&self.partial, &self.path).map_err(failed)
    }
}

/// Samples as the bytes of a `.npy` file (float32, shape (N,) or (N, d), the first `dims`
/// components of each), for a download; a sample that is not finite is an error.
pub fn npy_bytes(name: &str, samples: &[[f32; 4]], dims: usize) -> Result<Vec<u8>, ExportError> {
    if let Some(k) = samples.iter().position(|s| s[..dims].iter().any(|x| !x.is_finite())) {
        let sample = samples[k][..dims].to_vec();
        return Err(ExportError::NonFinite { index: k as u64, sample, path: name.into() });
    }
    let n = samples.len() as u64;
    let shape: Vec<u64> = if dims == 1 { vec![n] } else { vec![n, dims as u64] };
    let ctx = |source| ExportError::Write { path: name.into(), source };
    let mut out = std::io::Cursor::new(Vec::new());
    let mut w = npyz::WriteOptions::<f32>::new()
        .default_dtype()
        .shape(&shape)
        .writer(&mut out)
        .begin_nd()
        .map_err(ctx)?;
    for s in samples {
        w.extend(s[..dims].iter().copied()).map_err(ctx)?;
    }
    w.finish().map_err(ctx)?;
    Ok(out.into_inner())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sample that is not finite stops the export with an error that says which, and the
    /// destination is never written: nothing of it, under its name or the partial one.
    #[test]
    fn a_non_finite_sample_stops_the_export_and_leaves_nothing() {
        let dir = std::env::temp_dir().join(format!("warpscope-export-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        for name in ["nan.npy", "inf.csv"] {
            let path = dir.join(name);
            let mut w = SampleWriter::create(&path, 3, 2).unwrap();
            w.write(&[[0.5, 0.25, 0.0, 1.0]]).unwrap();
            let bad = if name.ends_with("npy") { f32::NAN } else { f32::INFINITY };
            let e = w.write(&[[0.1, 0.2, 0.0, 1.0], [0.3, bad, 0.0, 1.0]]).unwrap_err();
            assert!(matches!(e, ExportError::NonFinite { index: 2, .. }), "{e:?}");
            assert!(e.to_string().contains(&format!("{} is not written", path.display())), "{e}");
            drop(w);
            assert!(!path.exists(), "{name} was written");
            assert!(!crate::figure::render::partial_path(&path).exists(), "{name}'s partial file was left");
        }
        // Finite samples are written whole, under the name asked for.
        let path = dir.join("ok.npy");
        let mut w = SampleWriter::create(&path, 2, 1).unwrap();
        w.write(&[[0.5, 0.0, 0.0, 1.0], [0.75, 0.0, 0.0, 1.0]]).unwrap();
        w.finish().unwrap();
        let bytes = std::fs::read(&path).unwrap();
        let values: Vec<f32> = npyz::NpyFile::new(&bytes[..]).unwrap().into_vec().unwrap();
        assert_eq!(values, vec![0.5, 0.75]);
    }
}
