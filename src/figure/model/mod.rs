//! What a figure shows: its panels (histograms, points, grids, charts, weights, fields),
//! assembled from a scene's views (src/figure/views/) with the labels and warnings around
//! them.

mod assemble;
pub(crate) mod binning;
mod hue;
mod integration;

pub use crate::figure::views::GpuInputs;
pub use assemble::{canonical_points, chi_square_text, edited_heading, p_text};
pub use binning::MAX_HISTOGRAM_BINS;
pub use hue::{Hue, MethodKind};
pub use integration::{fill_caption, integration_panels, trace_warnings};

/// One panel of a figure.
/// Serialised (serde) as the figure's model: what the page publishes and the tests compare.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub enum Panel {
    Histogram(Histogram),
    Points(PointPanel),
    Grid(GridPanel),
    Lines(LineChart),
    Weights(WeightPanel),
    Field(FieldPanel),
    Text(TextPanel),
}

/// Lines of text in type of one width (code, a recipe, a derivation), drawn as large as
/// the panel lets the longest line fit.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TextPanel {
    pub title: String,
    pub text: String,
}

/// A hemisphere integrand seen from above: each direction (x, y, z >= 0) drawn at (x, y)
/// and shaded by f there (radiance times cos theta), with sample directions marked.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct FieldPanel {
    pub title: String,
    /// Cells per side over [-1, 1]^2.
    pub resolution: usize,
    /// f per cell, row by row from y = -1 up; NaN outside the unit disk (null in JSON).
    #[serde(deserialize_with = "lenient::numbers")]
    pub values: Vec<f64>,
    pub max: f64,
    /// (x, y) of the first sample directions, and the colour of the method that draws them.
    #[serde(deserialize_with = "lenient::points")]
    pub marks: Vec<[f64; 2]>,
    pub marks_hue: Hue,
    /// What the shades mean, for the line under the view.
    pub legend: String,
    /// Whether [-1, 1]^2 is the hemisphere seen from above (its horizon drawn) or an image.
    pub horizon: bool,
    /// Values in [-max, max] on a diverging scale, white at 0 (a chi-square residual), rather
    /// than 0 to max on a sequential one.
    pub diverging: bool,
    /// The names of the x and y axes where the cells lie on [0, 1]^2 with axes drawn (a
    /// residual map's chart); None for a picture (the hemisphere from above, an image).
    pub axes: Option<(String, String)>,
}

impl Panel {
    pub fn title(&self) -> &str {
        match self {
            Panel::Histogram(h) => &h.title,
            Panel::Points(p) => &p.title,
            Panel::Grid(g) => &g.title,
            Panel::Lines(l) => &l.title,
            Panel::Weights(w) => &w.title,
            Panel::Field(f) => &f.title,
            Panel::Text(t) => &t.title,
        }
    }
}

/// Samples of a pdf on the curve of the integrand, coloured by their weight 1/p.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct WeightPanel {
    pub title: String,
    pub x: (f64, f64),
    pub y: (f64, f64),
    #[serde(deserialize_with = "lenient::points")]
    pub curve: Vec<[f64; 2]>,
    /// (x, f(x), 1/p(x)) of the first samples.
    #[serde(deserialize_with = "lenient::points")]
    pub marks: Vec<[f64; 3]>,
}

/// Curves against a common x axis, either axis optionally logarithmic.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct LineChart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub log_x: bool,
    pub log_y: bool,
    pub series: Vec<Series>,
    /// The y axis's labels where its values are not numbers to read (blocks of rows, one a
    /// method): each at its value; empty for numeric ticks.
    pub y_marks: Vec<(f64, String)>,
}

#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Series {
    pub name: String,
    #[serde(deserialize_with = "lenient::points")]
    pub points: Vec<[f64; 2]>,
    /// What it shows, which decides its colour; reference lines use `None` (drawn grey
    /// and dashed).
    pub color: Option<Hue>,
    /// (x, low, high) of a shaded band, such as a 95% interval.
    #[serde(deserialize_with = "lenient::points")]
    pub band: Vec<[f64; 3]>,
    /// A reference line drawn dotted rather than dashed (a second guide).
    pub dotted: bool,
    /// Whether each point is marked (measurements); shapes and curves are lines only.
    pub markers: bool,
    /// Marks alone, no line through them (where a rule evaluates f).
    pub points_only: bool,
    /// Points taken in pairs, each pair a segment of its own (intervals stacked in rows).
    pub segments: bool,
}

impl Series {
    /// Measured points in the colour of `color`, each marked.
    pub fn measured(name: impl Into<String>, points: Vec<[f64; 2]>, color: Hue) -> Series {
        Series {
            name: name.into(),
            points,
            color: Some(color),
            band: Vec::new(),
            dotted: false,
            markers: true,
            points_only: false,
            segments: false,
        }
    }

    /// A densely sampled curve or a shape's outline in the colour of `color`: a line only.
    pub fn curve(name: impl Into<String>, points: Vec<[f64; 2]>, color: Hue) -> Series {
        Series { markers: false, ..Series::measured(name, points, color) }
    }

    /// Segments from consecutive pairs of `ends`, in the colour of `color`; `marked` puts a
    /// mark at each one's middle.
    pub fn segments(name: impl Into<String>, ends: Vec<[f64; 2]>, color: Hue, marked: bool) -> Series {
        Series { markers: marked, segments: true, ..Series::measured(name, ends, color) }
    }

    /// The exact value, named with it: a thin solid line, unlike every guide.
    pub fn exact(value: f64, points: Vec<[f64; 2]>) -> Series {
        Series::curve(format!("exact {value:.6}"), points, Hue::Exact)
    }

    /// A grey reference line: dashed, or dotted for a second one.
    pub fn guide(name: impl Into<String>, points: Vec<[f64; 2]>, dotted: bool) -> Series {
        Series {
            name: name.into(),
            points,
            color: None,
            band: Vec::new(),
            dotted,
            markers: true,
            points_only: false,
            segments: false,
        }
    }
}

#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Histogram {
    pub title: String,
    pub x_label: String,
    pub range: (f64, f64),
    /// Bar heights: density for continuous warps, probability for discrete ones.
    #[serde(deserialize_with = "lenient::numbers")]
    pub bars: Vec<f64>,
    /// Bar centres for discrete warps (None: equal bins across the range).
    pub centers: Option<Vec<f64>>,
    /// The analytic pdf (or probabilities) to draw over the bars.
    #[serde(deserialize_with = "lenient::points")]
    pub curve: Vec<[f64; 2]>,
    pub y_max: f64,
    /// Samples outside the drawn range.
    pub outside: usize,
    /// Whether the bars count the warp's own samples (which the window bins on the GPU).
    pub of_samples: bool,
}

#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct PointPanel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub x: (f64, f64),
    pub y: (f64, f64),
    pub count: u32,
    /// 2: draw (x, y); 3: project (x, y, z) with `view_from_world`.
    pub dims: u32,
    #[serde(with = "matrix")]
    pub view_from_world: Option<glam::Mat4>,
    /// The CDF drawn over the (X, xi) points of a 1D warp: the inversion diagram.
    #[serde(deserialize_with = "lenient::points")]
    pub cdf: Vec<[f64; 2]>,
    /// (X, xi) of the first few samples of a 1D warp, drawn as the lecture draws the
    /// method: from xi on the vertical axis across to the CDF, and down to X.
    #[serde(deserialize_with = "lenient::points")]
    pub mappings: Vec<[f64; 2]>,
    /// A discrete warp's outcomes, each labelled on the x axis (a die's six).
    #[serde(deserialize_with = "lenient::numbers")]
    pub outcomes: Vec<f64>,
}

#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct GridPanel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub x: (f64, f64),
    pub y: (f64, f64),
    /// Outline of each cell, as a closed polyline in data space (the fills).
    #[serde(deserialize_with = "lenient::polylines")]
    pub cells: Vec<Vec<[f64; 2]>>,
    /// The grid's lines, xi1 = const then xi2 = const, as open polylines in data space
    /// (`simplify_curve`d): the cells' edges, each drawn once.
    #[serde(deserialize_with = "lenient::polylines")]
    pub lines: Vec<Vec<[f64; 2]>>,
    /// Area change 1/p at each cell's centre.
    #[serde(deserialize_with = "lenient::numbers")]
    pub inverse_pdf: Vec<f64>,
}

/// Everything drawn in a figure.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Figure {
    pub title: String,
    pub caption: String,
    pub footer: String,
    pub warnings: Vec<String>,
    pub panels: Vec<Panel>,
}

/// The model's numbers as JSON writes them, where a NaN or an infinity (a pixel outside the
/// disk, a weight 1/p where p = 0) is null: read back as NaN.
mod lenient {
    use serde::{Deserialize, Deserializer};

    pub struct Number(f64);

    impl<'de> Deserialize<'de> for Number {
        fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Number, D::Error> {
            Ok(Number(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN)))
        }
    }

    pub fn numbers<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
        Ok(Vec::<Number>::deserialize(d)?.into_iter().map(|n| n.0).collect())
    }

    pub fn points<'de, D: Deserializer<'de>, const K: usize>(d: D) -> Result<Vec<[f64; K]>, D::Error>
    where
        [Number; K]: Deserialize<'de>,
    {
        Ok(Vec::<[Number; K]>::deserialize(d)?.into_iter().map(|p| p.map(|n| n.0)).collect())
    }

    pub fn polylines<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<Vec<[f64; 2]>>, D::Error> {
        let lines = Vec::<Vec<[Number; 2]>>::deserialize(d)?;
        Ok(lines.into_iter().map(|l| l.into_iter().map(|p| p.map(|n| n.0)).collect()).collect())
    }
}

/// A view matrix in the figure's model as its 16 numbers, column by column.
mod matrix {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(m: &Option<glam::Mat4>, s: S) -> Result<S::Ok, S::Error> {
        m.map(|m| m.to_cols_array()).serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<glam::Mat4>, D::Error> {
        Ok(Option::<[f32; 16]>::deserialize(d)?.map(|a| glam::Mat4::from_cols_array(&a)))
    }
}

/// Default orbit of sphere and hemisphere point clouds: azimuth and elevation in radians.
pub const DEFAULT_ORBIT: (f32, f32) = (0.43, 0.43);

/// Orthographic view used for sphere and hemisphere point clouds.
pub fn sphere_view() -> glam::Mat4 {
    sphere_view_at(DEFAULT_ORBIT.0, DEFAULT_ORBIT.1)
}

/// Orthographic view from azimuth `yaw` and elevation `pitch` (radians), z up.
pub fn sphere_view_at(yaw: f32, pitch: f32) -> glam::Mat4 {
    let pitch = pitch.clamp(-1.5, 1.5);
    let eye = 3.0 * glam::Vec3::new(pitch.cos() * yaw.cos(), pitch.cos() * yaw.sin(), pitch.sin());
    let view = glam::Mat4::look_at_rh(eye, glam::Vec3::ZERO, glam::Vec3::Z);
    glam::Mat4::orthographic_rh(-1.3, 1.3, -1.3, 1.3, 0.1, 10.0) * view
}

/// A figure warns of a statistical rejection only at this significance: a decisive one,
/// so a correct warp is flagged about once in 10^4 figures and a warning on a slide is true
/// (and stays put as samples arrive). `check` runs the suite at 0.01.
pub const FIGURE_ALPHA: f64 = 1e-4;

#[cfg(test)]
mod tests {
    use super::*;

    /// A figure read back from its JSON is the figure, its NaNs and infinities (which JSON
    /// writes as null) as NaN, and its view matrix whole.
    #[test]
    fn the_model_reads_back_from_its_json() {
        let weights = WeightPanel {
            title: "w".into(),
            x: (0.0, 1.0),
            y: (0.0, 2.0),
            curve: vec![[0.0, 1.0], [1.0, f64::NAN]],
            marks: vec![[0.5, 1.0, f64::INFINITY], [0.25, 1.0, 2.0]],
        };
        let points = PointPanel {
            title: "p".into(),
            x_label: "x".into(),
            y_label: "y".into(),
            x: (-1.0, 1.0),
            y: (-1.0, 1.0),
            count: 3,
            dims: 3,
            view_from_world: Some(sphere_view()),
            cdf: Vec::new(),
            mappings: Vec::new(),
            outcomes: Vec::new(),
        };
        let figure = Figure {
            title: "t".into(),
            caption: "c".into(),
            footer: "f".into(),
            warnings: Vec::new(),
            panels: vec![Panel::Weights(weights), Panel::Points(points)],
        };
        let back: Figure = serde_json::from_value(serde_json::to_value(&figure).unwrap()).unwrap();
        let Panel::Weights(w) = &back.panels[0] else { panic!("{back:?}") };
        assert_eq!(w.curve[0], [0.0, 1.0]);
        assert!(w.curve[1][1].is_nan() && w.marks[0][2].is_nan() && w.marks[1] == [0.25, 1.0, 2.0]);
        let Panel::Points(p) = &back.panels[1] else { panic!("{back:?}") };
        assert_eq!(p.view_from_world, Some(sphere_view()));
        assert_eq!(format!("{:?}", back.panels[1]), format!("{:?}", figure.panels[1]));
    }
}
