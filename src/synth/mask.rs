//! Source masks: which texels of the exemplar patches may come from. Polygons (the usable
//! region, or regions to avoid such as dust or a label) are triangulated with spade's
//! constrained Delaunay triangulation and rasterized; a PNG mask works too.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use spade::{ConstrainedDelaunayTriangulation, Point2, Triangulation};

use crate::error::{Error, Result};

/// Texels allowed as patch sources, row-major.
#[derive(Debug, Clone, PartialEq)]
pub struct SourceMask {
    pub width: u32,
    pub height: u32,
    pub allowed: Vec<bool>,
}

/// Where a synthesis's mask comes from, as a build or a project names it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
pub enum MaskSource {
    /// A mask file: an image (white = use) or a `.json` list of polygons.
    File(PathBuf),
    /// Polygons in the exemplar's texels.
    Polygons(Vec<MaskPolygon>),
}

impl MaskSource {
    /// The mask for an exemplar of `width` x `height` texels.
    pub fn load(&self, width: u32, height: u32) -> Result<SourceMask> {
        match self {
            MaskSource::File(path) => SourceMask::read(path, width, height),
            MaskSource::Polygons(polygons) => SourceMask::from_polygons(width, height, polygons),
        }
    }
}

/// A polygon in texel coordinates (x right, y down), and whether it adds or removes texels.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaskPolygon {
    pub points: Vec<[f64; 2]>,
    /// True: texels inside may be used; false: texels inside are avoided.
    pub include: bool,
}

impl SourceMask {
    /// Every texel allowed.
    pub fn full(width: u32, height: u32) -> Self {
        Self {
            width,
            height,
            allowed: vec![true; width as usize * height as usize],
        }
    }

    /// From polygons: texels whose centres lie inside an `include` polygon (or everywhere, if
    /// there is none) and inside no `exclude` polygon.
    pub fn from_polygons(width: u32, height: u32, polygons: &[MaskPolygon]) -> Result<Self> {
        let any_include = polygons.iter().any(|p| p.include);
        let mut mask = Self {
            width,
            height,
            allowed: vec![!any_include; width as usize * height as usize],
        };
        for polygon in polygons.iter().filter(|p| p.include) {
            rasterize_polygon(polygon, width, height, |index| mask.allowed[index] = true)?;
        }
        for polygon in polygons.iter().filter(|p| !p.include) {
            rasterize_polygon(polygon, width, height, |index| mask.allowed[index] = false)?;
        }
        Ok(mask)
    }

    /// From a PNG, JPEG or EXR (decoded as captures are, truncation refused): texels whose
    /// mean channel is at least half are allowed.
    pub fn from_image(path: &Path, width: u32, height: u32) -> Result<Self> {
        let image =
            crate::io::image_file::DecodedImage::read(path).map_err(|error| match error {
                Error::ImageDecode { path, message } => Error::Mask {
                    path,
                    message: format!(
                        "{}; expected a mask image (PNG, JPEG or EXR; white = use, black = \
                         avoid)",
                        message.trim_end_matches("; expected a PNG, JPEG or EXR file")
                    ),
                },
                other => other,
            })?;
        let (found_width, found_height) = image.dimensions();
        if (found_width, found_height) != (width, height) {
            return Err(Error::Mask {
                path: path.to_path_buf(),
                message: format!(
                    "it is {found_width}x{found_height} but the shading map is {width}x{height}: \
                     expected a mask of the map's size"
                ),
            });
        }
        let linear = crate::io::image_file::Encoding::Linear;
        let allowed = (0..height)
            .flat_map(|y| (0..width).map(move |x| (x, y)))
            .map(|(x, y)| image.linear_pixel(linear, x, y).element_sum() / 3.0 >= 0.5)
            .collect();
        Ok(Self {
            width,
            height,
            allowed,
        })
    }

    /// Reads a mask file: `.json` holds a list of polygons, anything else is an image.
    pub fn read(path: &Path, width: u32, height: u32) -> Result<Self> {
        let is_json = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("json"));
        if !is_json {
            return Self::from_image(path, width, height);
        }
        let text =
            crate::io::input_file::read_text_file(path, "a mask (an image or JSON polygons)")?;
        let polygons: Vec<MaskPolygon> = serde_json::from_str(&text).map_err(|e| Error::Mask {
            path: path.to_path_buf(),
            message: format!(
                "{}; expected [{{\"points\": [[x, y], ...], \"include\": true}}, ...]",
                crate::io::json_words::json_error_words(&e)
            ),
        })?;
        Self::from_polygons(width, height, &polygons)
    }

    /// A summed-area table of allowed texels, (width + 1) x (height + 1).
    pub fn summed_area(&self) -> Vec<u32> {
        let (w, h) = (self.width as usize, self.height as usize);
        let mut table = vec![0u32; (w + 1) * (h + 1)];
        for y in 0..h {
            let mut row = 0u32;
            for x in 0..w {
                row += self.allowed[y * w + x] as u32;
                table[(y + 1) * (w + 1) + x + 1] = table[y * (w + 1) + x + 1] + row;
            }
        }
        table
    }
}

/// Calls `set` with the index of every texel whose centre lies inside the polygon, by
/// triangulating it (constrained Delaunay, edges as constraints) and filling the triangles
/// that lie inside.
fn rasterize_polygon(
    polygon: &MaskPolygon,
    width: u32,
    height: u32,
    mut set: impl FnMut(usize),
) -> Result<()> {
    let points = &polygon.points;
    if points.len() < 3
        || points
            .iter()
            .any(|p| !p[0].is_finite() || !p[1].is_finite())
    {
        return Err(Error::parameter(
            "mask polygon",
            format!("{} points", points.len()),
            "at least 3 points with finite coordinates",
        ));
    }
    let mut triangulation = ConstrainedDelaunayTriangulation::<Point2<f64>>::new();
    let mut handles = Vec::with_capacity(points.len());
    for p in points {
        let handle = triangulation.insert(Point2::new(p[0], p[1])).map_err(|e| {
            Error::parameter(
                "mask polygon point",
                format!("{p:?}"),
                format!("a valid point ({e:?})"),
            )
        })?;
        handles.push(handle);
    }
    for i in 0..handles.len() {
        let (a, b) = (handles[i], handles[(i + 1) % handles.len()]);
        if a != b && triangulation.can_add_constraint(a, b) {
            triangulation.add_constraint(a, b);
        }
    }
    for face in triangulation.inner_faces() {
        let [a, b, c] = face.vertices().map(|v| v.position());
        let centroid = [(a.x + b.x + c.x) / 3.0, (a.y + b.y + c.y) / 3.0];
        // A triangle of the triangulation lies inside the polygon or outside it entirely.
        if !inside_polygon(points, centroid) {
            continue;
        }
        let (min_x, max_x) = (a.x.min(b.x).min(c.x), a.x.max(b.x).max(c.x));
        let (min_y, max_y) = (a.y.min(b.y).min(c.y), a.y.max(b.y).max(c.y));
        let x0 = (min_x - 0.5).ceil().max(0.0) as u32;
        let y0 = (min_y - 0.5).ceil().max(0.0) as u32;
        let x1 = ((max_x - 0.5).floor().min(width as f64 - 1.0)).max(-1.0) as i64;
        let y1 = ((max_y - 0.5).floor().min(height as f64 - 1.0)).max(-1.0) as i64;
        for y in y0 as i64..=y1 {
            for x in x0 as i64..=x1 {
                let centre = [x as f64 + 0.5, y as f64 + 0.5];
                if inside_triangle([a.x, a.y], [b.x, b.y], [c.x, c.y], centre) {
                    set(y as usize * width as usize + x as usize);
                }
            }
        }
    }
    Ok(())
}

fn inside_triangle(a: [f64; 2], b: [f64; 2], c: [f64; 2], p: [f64; 2]) -> bool {
    let cross = |o: [f64; 2], u: [f64; 2], v: [f64; 2]| {
        (u[0] - o[0]) * (v[1] - o[1]) - (u[1] - o[1]) * (v[0] - o[0])
    };
    let (d1, d2, d3) = (cross(a, b, p), cross(b, c, p), cross(c, a, p));
    let negative = d1 < 0.0 || d2 < 0.0 || d3 < 0.0;
    let positive = d1 > 0.0 || d2 > 0.0 || d3 > 0.0;
    !(negative && positive)
}

/// Even-odd rule.
fn inside_polygon(points: &[[f64; 2]], p: [f64; 2]) -> bool {
    let mut inside = false;
    let mut j = points.len() - 1;
    for i in 0..points.len() {
        let (a, b) = (points[i], points[j]);
        if (a[1] > p[1]) != (b[1] > p[1])
            && p[0] < (b[0] - a[0]) * (p[1] - a[1]) / (b[1] - a[1]) + a[0]
        {
            inside = !inside;
        }
        j = i;
    }
    inside
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_concave_polygon_and_a_hole_rasterize_to_their_texels() {
        // An L shape over a 10x10 map: the left column band and the bottom band, 4 wide.
        let l_shape = MaskPolygon {
            points: vec![
                [0.0, 0.0],
                [4.0, 0.0],
                [4.0, 6.0],
                [10.0, 6.0],
                [10.0, 10.0],
                [0.0, 10.0],
            ],
            include: true,
        };
        let mask = SourceMask::from_polygons(10, 10, std::slice::from_ref(&l_shape)).unwrap();
        assert_eq!(mask.allowed.iter().filter(|&&a| a).count(), 4 * 6 + 10 * 4);
        assert!(mask.allowed[0] && !mask.allowed[5] && mask.allowed[9 * 10 + 9]);
        let hole = MaskPolygon {
            points: vec![[1.0, 7.0], [3.0, 7.0], [3.0, 9.0], [1.0, 9.0]],
            include: false,
        };
        let mask = SourceMask::from_polygons(10, 10, &[l_shape, hole]).unwrap();
        assert_eq!(mask.allowed.iter().filter(|&&a| a).count(), 64 - 4);
        let sums = mask.summed_area();
        assert_eq!(*sums.last().unwrap(), 60);
        assert!(SourceMask::from_polygons(
            4,
            4,
            &[MaskPolygon {
                points: vec![[0.0, 0.0]],
                include: true
            }]
        )
        .is_err());
    }
}
