//! Writing samples as `.npy` (float32, shape (N,) or (N, d)) or `.csv`.

use anyhow::{Context, bail};
use npyz::WriterBuilder;
use std::io::Write;
use std::path::Path;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Npy,
    Csv,
}

impl Format {
    pub fn from_path(path: &Path) -> anyhow::Result<Format> {
        match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
            Some("npy") => Ok(Format::Npy),
            Some("csv") => Ok(Format::Csv),
            _ => bail!("cannot tell the format of {}: name it .npy or .csv", path.display()),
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
    pub fn create(path: &Path, n: u64, dims: usize) -> anyhow::Result<SampleWriter> {
        let format = Format::from_path(path)?;
        let partial = crate::figure::render::partial_path(path);
        let file =
            std::fs::File::create(&partial).with_context(|| format!("cannot write {}", path.display()))?;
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
                        .with_context(|| format!("cannot write {}", path.display()))?,
                )
            }
            Format::Csv => {
                let mut out = out;
                let names = ["x", "y", "z"];
                writeln!(out, "{}", names[..dims].join(","))?;
                Inner::Csv(out)
            }
        };
        Ok(SampleWriter { inner: Some(inner), dims, path: path.to_path_buf(), partial, written: 0 })
    }

    /// Appends samples, keeping the first `dims` components of each; a sample that is not
    /// finite is an error (nothing is written).
    pub fn write(&mut self, samples: &[[f32; 4]]) -> anyhow::Result<()> {
        if let Some(k) = samples.iter().position(|s| s[..self.dims].iter().any(|x| !x.is_finite())) {
            anyhow::bail!(
                "sample {} is {:?}: not finite, so {} is not written",
                self.written + k as u64,
                &samples[k][..self.dims],
                self.path.display()
            );
        }
        self.written += samples.len() as u64;
        let path = self.path.display().to_string();
        let ctx = || format!("writing {path}");
        match self.inner.as_mut().expect("not finished") {
            Inner::Npy(w) => {
                for s in samples {
                    w.extend(s[..self.dims].iter().copied()).with_context(ctx)?;
                }
            }
            Inner::Csv(w) => {
                for s in samples {
                    let cells: Vec<String> = s[..self.dims].iter().map(|x| x.to_string()).collect();
                    writeln!(w, "{}", cells.join(",")).with_context(ctx)?;
                }
            }
        }
        Ok(())
    }

    pub fn finish(mut self) -> anyhow::Result<()> {
        let path = self.path.display().to_string();
        match self.inner.as_mut().expect("not finished") {
            Inner::Npy(_) => {
                let Some(Inner::Npy(w)) = self.inner.take() else { unreachable!("matched above") };
                if let Err(e) = w.finish() {
                    let _ = std::fs::remove_file(&self.partial);
                    return Err(e).with_context(|| format!("writing {path}"));
                }
            }
            Inner::Csv(w) => {
                w.flush().with_context(|| format!("writing {path}"))?;
                self.inner = None;
            }
        }
        std::fs::rename(&self.partial, &self.path).with_context(|| format!("writing {path}"))
    }
}
