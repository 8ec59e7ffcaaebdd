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
pub struct SampleWriter {
    inner: Inner,
    dims: usize,
    path: String,
}

enum Inner {
    Npy(npyz::NpyWriter<f32, std::io::BufWriter<std::fs::File>>),
    Csv(std::io::BufWriter<std::fs::File>),
}

impl SampleWriter {
    pub fn create(path: &Path, n: u64, dims: usize) -> anyhow::Result<SampleWriter> {
        let format = Format::from_path(path)?;
        let file = std::fs::File::create(path).with_context(|| format!("cannot write {}", path.display()))?;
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
        Ok(SampleWriter { inner, dims, path: path.display().to_string() })
    }

    /// Appends samples, keeping the first `dims` components of each.
    pub fn write(&mut self, samples: &[[f32; 4]]) -> anyhow::Result<()> {
        let ctx = || format!("writing {}", self.path);
        match &mut self.inner {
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

    pub fn finish(self) -> anyhow::Result<()> {
        let path = self.path;
        match self.inner {
            Inner::Npy(w) => w.finish().with_context(|| format!("writing {path}"))?,
            Inner::Csv(mut w) => w.flush().with_context(|| format!("writing {path}"))?,
        }
        Ok(())
    }
}
