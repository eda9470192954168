//! Plots of trajectory columns against time, to SVG and PNG (what the seed's
//! examples do with matplotlib).

use dyn_runtime::{Dynamics, SimError, Trajectory};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

/// A plot of named series: lines of trajectory columns against time, or
/// markers of any `(x, y)` points (a root locus against speed).
pub struct Plot {
    title: String,
    x_label: String,
    y_label: String,
    series: Vec<(String, Vec<(f64, f64)>)>,
    size: (u32, u32),
    markers: bool,
    y_range: Option<(f64, f64)>,
    band: Option<(f64, f64, String)>,
}

/// `traj.plot(&["theta", "phi"])` on any trajectory.
pub trait PlotTrajectory {
    /// A plot of the named states or outputs; an error names a column that
    /// does not exist.
    fn plot(&self, columns: &[&str]) -> Result<Plot, SimError>;

    /// Writes `dir/stem.csv` and a plot of `columns` beside it as
    /// `dir/stem.svg` and `dir/stem.png`; returns the CSV's path.
    fn save_run(&self, dir: impl AsRef<Path>, stem: &str, columns: &[&str]) -> Result<std::path::PathBuf, SimError>;
}

impl<M: Dynamics> PlotTrajectory for Trajectory<M> {
    fn plot(&self, columns: &[&str]) -> Result<Plot, SimError> {
        let mut series = Vec::new();
        for &c in columns {
            let values = self.column(c).ok_or_else(|| SimError::UnknownColumn {
                name: c.to_string(),
                columns: self.column_names().map(String::from).collect(),
            })?;
            series.push((c.to_string(), self.times().iter().copied().zip(values).collect()));
        }
        Ok(Plot::new(series))
    }

    fn save_run(&self, dir: impl AsRef<Path>, stem: &str, columns: &[&str]) -> Result<std::path::PathBuf, SimError> {
        let dir = dir.as_ref();
        std::fs::create_dir_all(dir).map_err(|e| crate::output::at(dir, e))?;
        let csv = dir.join(format!("{stem}.csv"));
        self.save_csv(&csv)?;
        let plot = self.plot(columns)?.title(stem);
        plot.save_svg(dir.join(format!("{stem}.svg")))?;
        plot.save_png(dir.join(format!("{stem}.png")))?;
        Ok(csv)
    }
}

static FONT: Once = Once::new();

fn register_font() {
    FONT.call_once(|| {
        // The font is embedded; registering it cannot fail on a valid file.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular());
    });
}

/// A drawing failure with the file it was drawing into.
fn in_file(path: &Path, e: SimError) -> SimError {
    match e {
        SimError::Io(e) => SimError::Io(crate::output::at(path, e)),
        other => other,
    }
}

fn failed(e: impl std::fmt::Display) -> SimError {
    SimError::Io(std::io::Error::other(e.to_string()))
}

impl Plot {
    /// Named series of `(x, y)` points, drawn as lines against time until
    /// told otherwise.
    pub fn new(series: Vec<(String, Vec<(f64, f64)>)>) -> Plot {
        Plot {
            title: String::new(),
            x_label: "time [s]".to_string(),
            y_label: String::new(),
            series,
            size: (900, 540),
            markers: false,
            y_range: None,
            band: None,
        }
    }

    /// The horizontal axis's label (`"time [s]"` by default).
    pub fn x_label(mut self, label: &str) -> Self {
        self.x_label = label.to_string();
        self
    }

    /// Draws each point as a dot instead of joining the points.
    pub fn markers(mut self) -> Self {
        self.markers = true;
        self
    }

    /// Fixes the vertical range (points outside it are clipped).
    pub fn y_range(mut self, lo: f64, hi: f64) -> Self {
        self.y_range = Some((lo, hi));
        self
    }

    /// Shades `x0 <= x <= x1` and names the band in the legend.
    pub fn band(mut self, x0: f64, x1: f64, label: &str) -> Self {
        self.band = Some((x0, x1, label.to_string()));
        self
    }

    /// The caption above the plot (none by default).
    pub fn title(mut self, title: &str) -> Self {
        self.title = title.to_string();
        self
    }

    /// The vertical axis's label (none by default).
    pub fn y_label(mut self, label: &str) -> Self {
        self.y_label = label.to_string();
        self
    }

    /// The image's width and height in pixels (900 x 540 by default).
    pub fn size(mut self, width: u32, height: u32) -> Self {
        self.size = (width, height);
        self
    }

    /// Draws the plot into an SVG file; an error names the path.
    pub fn save_svg(&self, path: impl AsRef<Path>) -> Result<(), SimError> {
        register_font();
        let path = path.as_ref();
        let root = SVGBackend::new(path, self.size).into_drawing_area();
        self.draw(root).map_err(|e| in_file(path, e))
    }

    /// Draws the plot into a PNG file; an error names the path.
    pub fn save_png(&self, path: impl AsRef<Path>) -> Result<(), SimError> {
        register_font();
        let path = path.as_ref();
        let root = BitMapBackend::new(path, self.size).into_drawing_area();
        self.draw(root).map_err(|e| in_file(path, e))
    }

    // `!(a > b)` also catches NaN bounds (an all-NaN column).
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<(), SimError>
    where
        DB::ErrorType: 'static,
    {
        root.fill(&WHITE).map_err(failed)?;
        let points = self.series.iter().flat_map(|(_, p)| p.iter());
        let (mut t0, mut t1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
        for &(t, y) in points {
            t0 = t0.min(t);
            t1 = t1.max(t);
            if y.is_finite() {
                y0 = y0.min(y);
                y1 = y1.max(y);
            }
        }
        if !(t1 > t0) {
            t1 = t0 + 1.0;
        }
        if !(y1 > y0) {
            (y0, y1) = (y0 - 1.0, y0 + 1.0);
        }
        let pad = 0.05 * (y1 - y0);
        let (lo, hi) = self.y_range.unwrap_or((y0 - pad, y1 + pad));
        let mut chart = ChartBuilder::on(&root)
            .caption(&self.title, ("sans-serif", 22))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(t0..t1, lo..hi)
            .map_err(failed)?;
        chart.configure_mesh().x_desc(&self.x_label).y_desc(&self.y_label).draw().map_err(failed)?;
        if let Some((b0, b1, label)) = &self.band {
            let shade = RGBColor(120, 200, 120).mix(0.25);
            chart
                .draw_series(std::iter::once(Rectangle::new([(*b0, lo), (*b1, hi)], shade.filled())))
                .map_err(failed)?
                .label(label.as_str())
                .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 20, y + 5)], shade.filled()));
        }
        for (k, (name, points)) in self.series.iter().enumerate() {
            let color = Palette99::pick(k).to_rgba();
            let inside = points.iter().copied().filter(|&(_, y)| y >= lo && y <= hi);
            let drawn = if self.markers {
                chart.draw_series(inside.map(|p| Circle::new(p, 2, color.filled())))
            } else {
                chart.draw_series(LineSeries::new(points.iter().copied(), color.stroke_width(2)))
            };
            drawn
                .map_err(failed)?
                .label(name.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
        }
        chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw().map_err(failed)?;
        root.present().map_err(failed)?;
        Ok(())
    }
}
