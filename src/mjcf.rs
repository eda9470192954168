//! MuJoCo's MJCF models at run time (feature `mjcf`): the file's kinematic
//! tree as a [`TreeModel`], read by roxmltree. What it takes, as MuJoCo
//! compiles it:
//!
//! - bodies with `pos` and any of MJCF's orientations (`quat`, `axisangle`,
//!   `euler` with the compiler's `eulerseq`, `xyaxes`, `zaxis`), angles in
//!   the compiler's `angle` (degrees unless it says radians);
//! - `hinge`, `slide` and `free` joints (and `<freejoint/>`), several to a
//!   body, each at its `pos` about its `axis`, with `damping`,
//!   `stiffness`, `springref`, `armature`, `range` and `frictionloss`;
//! - `<default>` classes, nested, chosen by `class` and the bodies'
//!   `childclass`;
//! - inertia from `<inertial>` or, without one (the compiler's
//!   `inertiafromgeom="auto"`), from the geoms: spheres, capsules,
//!   cylinders, boxes and ellipsoids, placed by `pos`, an orientation or
//!   `fromto`, of their `mass` or `density` (default 1000);
//! - gravity from `<option gravity>`.
//!
//! The coordinates are MuJoCo's `qpos` (a free joint's position then its
//! quaternion, here `(x, y, z, w)` where MuJoCo writes `(w, x, y, z)`), the
//! neutral state the file's pose. The speeds are MuJoCo's `qvel` except a
//! free joint's velocity, which is in the body's axes (Pinocchio's
//! convention; MuJoCo's is the world's). The specified inputs are
//! generalized forces (MuJoCo's `qfrc_applied`); actuators, tendons,
//! contacts and joint limits, which MuJoCo turns into constraints, are not
//! in the model.
//!
//! Errors name the element and its line.

// Index loops read best in the small rotations.
#![allow(clippy::needless_range_loop)]
// `!(x > 0.0)` is how a value is refused along with NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use crate::tree::{
    matmul, rpy, turn, Body, Geometry, Inertia, Joint, JointDynamics, JointInfo, JointKind, Limits, Transform,
    TreeModel, TreeVisual,
};
use std::collections::HashMap;

/// Why an MJCF file could not be made a model.
#[derive(Debug)]
pub enum MjcfError {
    /// The file could not be read, or is not XML (roxmltree's message).
    Parse(String),
    /// An element or attribute this reader does not take.
    Unsupported {
        /// What it is, in MJCF's words.
        what: String,
    },
    /// An attribute whose value is not what MJCF allows there.
    Value {
        /// The attribute.
        attribute: String,
        /// Its value.
        value: String,
        /// What it should be.
        expected: String,
    },
    /// A class that no `<default>` declares.
    Class {
        /// The class.
        class: String,
    },
    /// A body that no joint moves nothing, or an inertia no body has.
    Inertia {
        /// What is wrong, naming the body.
        what: String,
    },
    /// The bodies do not make a tree model ([`crate::tree::TreeError`]).
    Tree(String),
    /// One of the errors above, at this line of the file.
    At {
        /// The line (from 1) of the element at fault.
        line: u32,
        /// The element's name.
        element: String,
        /// What is wrong there.
        error: Box<MjcfError>,
    },
}

impl std::fmt::Display for MjcfError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            MjcfError::Parse(m) => write!(f, "the MJCF could not be read: {m}"),
            MjcfError::Unsupported { what } => write!(f, "{what} is not read by rudy"),
            MjcfError::Value { attribute, value, expected } => {
                write!(f, "`{attribute}=\"{value}\"`: expected {expected}")
            }
            MjcfError::Class { class } => write!(f, "class `{class}` is not declared by any <default>"),
            MjcfError::Inertia { what } => write!(f, "{what}"),
            MjcfError::Tree(m) => write!(f, "{m}"),
            MjcfError::At { line, element, error } => write!(f, "line {line}, <{element}>: {error}"),
        }
    }
}

impl std::error::Error for MjcfError {}

/// The model in the MJCF file at `path`.
pub fn read_file(path: impl AsRef<std::path::Path>) -> Result<TreeModel, MjcfError> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|e| MjcfError::Parse(format!("{}: {e}", path.display())))?;
    read_from_string(&text)
}

/// The model described by MJCF text.
pub fn read_from_string(text: &str) -> Result<TreeModel, MjcfError> {
    let doc = roxmltree::Document::parse(text).map_err(|e| MjcfError::Parse(e.to_string()))?;
    let root = doc.root_element();
    if root.tag_name().name() != "mujoco" {
        return Err(MjcfError::Parse(format!("the root element is <{}>, not <mujoco>", root.tag_name().name())));
    }
    let mut reader = Reader::new(&doc, root)?;
    let world = child(root, "worldbody").ok_or_else(|| MjcfError::Parse("there is no <worldbody>".into()))?;
    for geom in world.children().filter(|n| n.has_tag_name("geom")) {
        reader.visual(geom, None, &Transform::identity(), "main", "world")?;
    }
    for body in world.children().filter(|n| n.has_tag_name("body")) {
        reader.body(body, None, Transform::identity(), "main")?;
    }
    let gravity = match child(root, "option").and_then(|o| o.attribute("gravity")) {
        Some(g) => reader.vector(child(root, "option").unwrap_or(root), "gravity", g)?,
        None => [0.0, 0.0, -9.81],
    };
    let Parts { bodies, names, joints, neutral, visuals } = reader.parts;
    let name = root.attribute("model").unwrap_or("mjcf");
    let model = TreeModel::new(name, bodies, names, joints, gravity).map_err(|e| MjcfError::Tree(e.to_string()))?;
    Ok(model.with_neutral(&neutral).with_visuals(visuals))
}

fn child<'a, 'i>(node: roxmltree::Node<'a, 'i>, tag: &str) -> Option<roxmltree::Node<'a, 'i>> {
    node.children().find(|n| n.has_tag_name(tag))
}

#[derive(Default)]
struct Parts {
    bodies: Vec<Body>,
    names: Vec<String>,
    joints: Vec<JointInfo>,
    neutral: Vec<f64>,
    visuals: Vec<TreeVisual>,
}

/// The attributes a default class gives each kind of element.
#[derive(Clone, Default)]
struct Class {
    joint: HashMap<String, String>,
    geom: HashMap<String, String>,
}

struct Reader<'a, 'i> {
    doc: &'a roxmltree::Document<'i>,
    classes: HashMap<String, Class>,
    degrees: bool,
    eulerseq: Vec<u8>,
    from_geoms: InertiaFromGeom,
    parts: Parts,
}

#[derive(Clone, Copy, PartialEq)]
enum InertiaFromGeom {
    Auto,
    Always,
    Never,
}

impl<'a, 'i> Reader<'a, 'i> {
    fn new(doc: &'a roxmltree::Document<'i>, root: roxmltree::Node<'a, 'i>) -> Result<Self, MjcfError> {
        let mut reader = Reader {
            doc,
            classes: HashMap::new(),
            degrees: true,
            eulerseq: b"xyz".to_vec(),
            from_geoms: InertiaFromGeom::Auto,
            parts: Parts::default(),
        };
        for compiler in root.children().filter(|n| n.has_tag_name("compiler")) {
            if let Some(angle) = compiler.attribute("angle") {
                reader.degrees = match angle {
                    "degree" => true,
                    "radian" => false,
                    _ => return Err(reader.value(compiler, "angle", angle, "`degree` or `radian`")),
                };
            }
            if let Some(seq) = compiler.attribute("eulerseq") {
                if seq.len() != 3 || !seq.bytes().all(|c| b"xyzXYZ".contains(&c)) {
                    return Err(reader.value(compiler, "eulerseq", seq, "three of x, y, z, X, Y, Z"));
                }
                reader.eulerseq = seq.as_bytes().to_vec();
            }
            if let Some(g) = compiler.attribute("inertiafromgeom") {
                reader.from_geoms = match g {
                    "auto" => InertiaFromGeom::Auto,
                    "true" => InertiaFromGeom::Always,
                    "false" => InertiaFromGeom::Never,
                    _ => return Err(reader.value(compiler, "inertiafromgeom", g, "`auto`, `true` or `false`")),
                };
            }
        }
        for default in root.children().filter(|n| n.has_tag_name("default")) {
            reader.default(default, &Class::default())?;
        }
        reader.classes.entry("main".into()).or_default();
        Ok(reader)
    }

    /// A `<default>` and its nested ones, each inheriting its parent's.
    fn default(&mut self, node: roxmltree::Node, parent: &Class) -> Result<(), MjcfError> {
        let name = node.attribute("class").unwrap_or("main").to_string();
        let mut class = parent.clone();
        for element in node.children().filter(|n| n.is_element()) {
            let into = match element.tag_name().name() {
                "joint" => &mut class.joint,
                "geom" => &mut class.geom,
                _ => continue,
            };
            for a in element.attributes() {
                into.insert(a.name().into(), a.value().into());
            }
        }
        for nested in node.children().filter(|n| n.has_tag_name("default")) {
            self.default(nested, &class)?;
        }
        self.classes.insert(name, class);
        Ok(())
    }

    fn at(&self, node: roxmltree::Node, error: MjcfError) -> MjcfError {
        let line = self.doc.text_pos_at(node.range().start).row;
        MjcfError::At { line, element: node.tag_name().name().into(), error: Box::new(error) }
    }

    fn value(&self, node: roxmltree::Node, attribute: &str, value: &str, expected: &str) -> MjcfError {
        let error = MjcfError::Value { attribute: attribute.into(), value: value.into(), expected: expected.into() };
        self.at(node, error)
    }

    fn numbers(&self, node: roxmltree::Node, attribute: &str, text: &str) -> Result<Vec<f64>, MjcfError> {
        text.split_whitespace()
            .map(|t| t.parse::<f64>().ok().filter(|x| x.is_finite()))
            .collect::<Option<Vec<f64>>>()
            .ok_or_else(|| self.value(node, attribute, text, "numbers"))
    }

    fn vector(&self, node: roxmltree::Node, attribute: &str, text: &str) -> Result<[f64; 3], MjcfError> {
        match self.numbers(node, attribute, text)?.as_slice() {
            &[x, y, z] => Ok([x, y, z]),
            _ => Err(self.value(node, attribute, text, "three numbers")),
        }
    }

    /// An attribute of `node`, else its class's default for `kind`.
    fn attribute<'n>(
        &'n self,
        node: roxmltree::Node<'n, 'n>,
        class: &'n Class,
        kind: Kind,
        name: &str,
    ) -> Option<&'n str> {
        node.attribute(name).or_else(|| {
            let map = match kind {
                Kind::Joint => &class.joint,
                Kind::Geom => &class.geom,
            };
            map.get(name).map(String::as_str)
        })
    }

    fn class(&self, node: roxmltree::Node, inherited: &str) -> Result<Class, MjcfError> {
        let name = node.attribute("class").unwrap_or(inherited);
        self.classes.get(name).cloned().ok_or_else(|| self.at(node, MjcfError::Class { class: name.into() }))
    }

    fn angle(&self, x: f64) -> f64 {
        if self.degrees {
            x.to_radians()
        } else {
            x
        }
    }

    /// The frame an element's `pos` and orientation attributes give, in
    /// its parent's.
    fn frame(
        &self,
        node: roxmltree::Node,
        attrs: &dyn Fn(&str) -> Option<String>,
    ) -> Result<Transform<f64>, MjcfError> {
        let translation = match attrs("pos") {
            Some(p) => self.vector(node, "pos", &p)?,
            None => [0.0; 3],
        };
        let mut given =
            ["quat", "axisangle", "euler", "xyaxes", "zaxis"].into_iter().filter_map(|a| attrs(a).map(|v| (a, v)));
        let rotation = match given.next() {
            None => Transform::identity().rotation,
            Some((a, v)) => {
                let n = self.numbers(node, a, &v)?;
                let bad = |expected: &str| self.value(node, a, &v, expected);
                match (a, n.as_slice()) {
                    ("quat", &[w, x, y, z]) => quaternion([x, y, z, w]).ok_or_else(|| bad("a nonzero quaternion"))?,
                    ("axisangle", &[x, y, z, angle]) => {
                        axis_angle([x, y, z], self.angle(angle)).ok_or_else(|| bad("a nonzero axis and an angle"))?
                    }
                    ("euler", &[a0, a1, a2]) => self.euler([a0, a1, a2]),
                    ("xyaxes", &[x0, x1, x2, y0, y1, y2]) => {
                        xyaxes([x0, x1, x2], [y0, y1, y2]).ok_or_else(|| bad("two independent axes"))?
                    }
                    ("zaxis", &[x, y, z]) => zaxis([x, y, z]).ok_or_else(|| bad("a nonzero axis"))?,
                    ("quat", _) => return Err(bad("four numbers (w x y z)")),
                    ("axisangle", _) => return Err(bad("four numbers (x y z angle)")),
                    ("xyaxes", _) => return Err(bad("six numbers")),
                    _ => return Err(bad("three numbers")),
                }
            }
        };
        Ok(Transform { rotation, translation })
    }

    /// MJCF's `euler`: turned about each axis of `eulerseq` in turn, a
    /// lowercase axis the frame's own (intrinsic), an uppercase one the
    /// parent's (extrinsic).
    fn euler(&self, angles: [f64; 3]) -> [[f64; 3]; 3] {
        let mut r = Transform::identity().rotation;
        for (k, &c) in self.eulerseq.iter().enumerate() {
            let mut axis = [0.0; 3];
            axis[(c.to_ascii_lowercase() - b'x') as usize] = 1.0;
            // A unit axis always has a rotation.
            let turn = axis_angle(axis, self.angle(angles[k])).unwrap_or(Transform::identity().rotation);
            r = if c.is_ascii_lowercase() { matmul(&r, &turn) } else { matmul(&turn, &r) };
        }
        r
    }

    /// A `<body>`: its frame `pose` after `offset` in body `parent`'s frame
    /// (the world's for `None`), its joints as a chain of bodies, its mass,
    /// then its children.
    fn body(
        &mut self,
        node: roxmltree::Node,
        parent: Option<usize>,
        offset: Transform<f64>,
        inherited: &str,
    ) -> Result<(), MjcfError> {
        let childclass = node.attribute("childclass").unwrap_or(inherited).to_string();
        if !self.classes.contains_key(&childclass) {
            return Err(self.at(node, MjcfError::Class { class: childclass }));
        }
        let name =
            node.attribute("name").map(String::from).unwrap_or_else(|| format!("body{}", self.parts.names.len()));
        let pose = offset.then(&self.frame(node, &|a| node.attribute(a).map(String::from))?);
        let (mut at, mut frame) = (parent, pose);
        for joint in node.children().filter(|n| n.has_tag_name("joint") || n.has_tag_name("freejoint")) {
            let (body, after) = self.joint(joint, at, frame, &pose, &name, &childclass)?;
            at = Some(body);
            frame = after;
        }
        let inertia = self.inertia(node, &childclass, &name)?;
        // Into its last joint's body, or welded to its parent (nothing for
        // the world).
        if let Some(b) = at {
            let moved = inertia.to_parent(&frame);
            self.parts.bodies[b].inertia = self.parts.bodies[b].inertia.add(&moved);
        }
        for geom in node.children().filter(|n| n.has_tag_name("geom")) {
            self.visual(geom, at, &frame, &childclass, &name)?;
        }
        for nested in node.children().filter(|n| n.has_tag_name("body")) {
            self.body(nested, at, frame, &childclass)?;
        }
        Ok(())
    }

    /// A geom's shape, fixed in tree body `body` whose frame is `frame` in
    /// it. Planes and height fields are not kept.
    fn visual(
        &mut self,
        node: roxmltree::Node,
        body: Option<usize>,
        frame: &Transform<f64>,
        childclass: &str,
        owner: &str,
    ) -> Result<(), MjcfError> {
        let (kind, size, at) = self.geom_frame(node, childclass)?;
        let class = self.class(node, childclass)?;
        let get = |a: &str| self.attribute(node, &class, Kind::Geom, a).map(String::from);
        let [a, b, c] = [size[0], size[1], size[2]];
        let geometry = match kind.as_str() {
            "sphere" => Geometry::Sphere { radius: a },
            "capsule" => Geometry::Capsule { radius: a, length: 2.0 * b },
            "cylinder" => Geometry::Cylinder { radius: a, length: 2.0 * b },
            "box" => Geometry::Box { size: [2.0 * a, 2.0 * b, 2.0 * c] },
            "ellipsoid" => Geometry::Ellipsoid { radii: [a, b, c] },
            "mesh" => Geometry::Mesh { file: get("mesh").unwrap_or_default(), scale: [1.0; 3] },
            _ => return Ok(()),
        };
        let rgba = match get("rgba") {
            Some(v) => match self.numbers(node, "rgba", &v)?.as_slice() {
                &[r, g, b, a] => [r, g, b, a],
                _ => return Err(self.value(node, "rgba", &v, "four numbers")),
            },
            None => [0.5, 0.5, 0.5, 1.0],
        };
        let name = get("name").unwrap_or_else(|| format!("{owner}_{}", self.parts.visuals.len()));
        self.parts.visuals.push(TreeVisual { name, body, pose: frame.then(&at), geometry, rgba });
        Ok(())
    }

    /// A joint of the body `owner`: a new tree body after `frame` (the
    /// body's frame so far, in `parent`'s), and the frame the body's own
    /// things sit in, in the new body's.
    fn joint(
        &mut self,
        node: roxmltree::Node,
        parent: Option<usize>,
        frame: Transform<f64>,
        pose: &Transform<f64>,
        owner: &str,
        childclass: &str,
    ) -> Result<(usize, Transform<f64>), MjcfError> {
        let free_element = node.has_tag_name("freejoint");
        let class = if free_element { Class::default() } else { self.class(node, childclass)? };
        let get = |a: &str| self.attribute(node, &class, Kind::Joint, a).map(String::from);
        let kind = if free_element { "free".to_string() } else { get("type").unwrap_or_else(|| "hinge".into()) };
        let number = |a: &str, default: f64| -> Result<f64, MjcfError> {
            match get(a) {
                Some(v) => match self.numbers(node, a, &v)?.as_slice() {
                    &[x] => Ok(x),
                    _ => Err(self.value(node, a, &v, "one number")),
                },
                None => Ok(default),
            }
        };
        let index = self.parts.joints.len();
        let name = get("name").unwrap_or_else(|| format!("joint{index}"));
        let at = match get("pos") {
            Some(p) => self.vector(node, "pos", &p)?,
            None => [0.0; 3],
        };
        let axis = match get("axis") {
            Some(a) => self.vector(node, "axis", &a)?,
            None => [0.0, 0.0, 1.0],
        };
        let norm = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
        if kind != "free" && !(norm > 1e-12) {
            return Err(self.value(node, "axis", &get("axis").unwrap_or_default(), "a nonzero axis"));
        }
        let axis = axis.map(|c| c / norm);
        let angular = kind == "hinge";
        let scale = |x: f64| if angular { self.angle(x) } else { x };
        if number("ref", 0.0)? != 0.0 {
            return Err(self.at(node, MjcfError::Unsupported { what: "a joint's `ref` (a nonzero reference)".into() }));
        }
        let dynamics = JointDynamics {
            damping: number("damping", 0.0)?,
            stiffness: number("stiffness", 0.0)?,
            reference: scale(number("springref", 0.0)?),
            armature: number("armature", 0.0)?,
        };
        let (joint, info_kind) = match kind.as_str() {
            "hinge" => (Joint::Revolute { axis }, JointKind::Revolute),
            "slide" => (Joint::Prismatic { axis }, JointKind::Prismatic),
            "free" => (Joint::Free, JointKind::Free),
            "ball" => {
                return Err(self.at(node, MjcfError::Unsupported { what: "a ball joint (take three hinges)".into() }))
            }
            other => return Err(self.value(node, "type", other, "`hinge`, `slide` or `free`")),
        };
        let limits = match get("range") {
            Some(r) if info_kind != JointKind::Free && get("limited").as_deref() != Some("false") => {
                match self.numbers(node, "range", &r)?.as_slice() {
                    &[lo, hi] => Some(Limits {
                        lower: scale(lo),
                        upper: scale(hi),
                        effort: f64::INFINITY,
                        velocity: f64::INFINITY,
                    }),
                    _ => return Err(self.value(node, "range", &r, "two numbers")),
                }
            }
            _ => None,
        };
        let friction = number("frictionloss", 0.0)?;
        let (coordinate, speed) = match self.parts.bodies.last() {
            Some(b) => (b.coordinate + b.joint.coordinate_count(), b.speed + b.joint.speed_count()),
            None => (0, 0),
        };
        let (placement, after) = match joint {
            Joint::Free => {
                if parent.is_some() {
                    let what = "a free joint below another body (MJCF puts them in the world's children)";
                    return Err(self.at(node, MjcfError::Unsupported { what: what.into() }));
                }
                // Its coordinates are the body's pose in the world (qpos).
                let q = pose.rotation;
                let quat = rotation_quaternion(&q);
                self.parts.neutral.extend(pose.translation);
                self.parts.neutral.extend(quat);
                (Transform::identity(), Transform::identity())
            }
            _ => {
                self.parts.neutral.push(0.0);
                let to = Transform { rotation: Transform::identity().rotation, translation: at };
                let back = Transform { rotation: Transform::identity().rotation, translation: at.map(|c| -c) };
                (frame.then(&to), back)
            }
        };
        self.parts.bodies.push(Body {
            parent,
            placement,
            joint,
            inertia: Inertia::zero(),
            coordinate,
            speed,
            dynamics,
        });
        self.parts.names.push(owner.into());
        self.parts.joints.push(JointInfo { name, kind: info_kind, coordinate, speed, limits, friction });
        Ok((self.parts.bodies.len() - 1, after))
    }

    /// The body's inertia in its own frame: its `<inertial>`, or its
    /// geoms'.
    fn inertia(&self, node: roxmltree::Node, childclass: &str, name: &str) -> Result<Inertia<f64>, MjcfError> {
        let inertial = child(node, "inertial");
        let use_geoms = match self.from_geoms {
            InertiaFromGeom::Always => true,
            InertiaFromGeom::Never => false,
            InertiaFromGeom::Auto => inertial.is_none(),
        };
        if !use_geoms {
            let Some(i) = inertial else { return Ok(Inertia::zero()) };
            let frame = self.frame(i, &|a| i.attribute(a).map(String::from))?;
            let mass = match i.attribute("mass") {
                Some(m) => self.numbers(i, "mass", m)?.first().copied().unwrap_or(-1.0),
                None => {
                    return Err(
                        self.at(i, MjcfError::Inertia { what: format!("body `{name}`: <inertial> without `mass`") })
                    )
                }
            };
            let about = match (i.attribute("diaginertia"), i.attribute("fullinertia")) {
                (Some(d), _) => {
                    let [a, b, c] = self.vector(i, "diaginertia", d)?;
                    [[a, 0.0, 0.0], [0.0, b, 0.0], [0.0, 0.0, c]]
                }
                (None, Some(f)) => match self.numbers(i, "fullinertia", f)?.as_slice() {
                    &[xx, yy, zz, xy, xz, yz] => [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]],
                    _ => return Err(self.value(i, "fullinertia", f, "six numbers (xx yy zz xy xz yz)")),
                },
                _ => {
                    return Err(self
                        .at(i, MjcfError::Inertia { what: format!("body `{name}`: <inertial> without an inertia") }))
                }
            };
            if !(mass >= 0.0) || (0..3).any(|k| !(about[k][k] >= 0.0)) {
                return Err(
                    self.at(i, MjcfError::Inertia { what: format!("body `{name}`: a negative mass or inertia") })
                );
            }
            let turned = turn(&frame.rotation, &about);
            return Ok(Inertia::from_mass_centre(mass, frame.translation, turned));
        }
        let mut total = Inertia::zero();
        for geom in node.children().filter(|n| n.has_tag_name("geom")) {
            total = total.add(&self.geom(geom, childclass, name)?);
        }
        Ok(total)
    }

    /// A geom's type, its three sizes and its frame in its body's, `fromto`
    /// resolved as MuJoCo does.
    fn geom_frame(
        &self,
        node: roxmltree::Node,
        childclass: &str,
    ) -> Result<(String, [f64; 3], Transform<f64>), MjcfError> {
        let class = self.class(node, childclass)?;
        let get = |a: &str| self.attribute(node, &class, Kind::Geom, a).map(String::from);
        let kind = get("type").unwrap_or_else(|| "sphere".into());
        let mut size = match get("size") {
            Some(s) => self.numbers(node, "size", &s)?,
            None => Vec::new(),
        };
        size.resize(3, 0.0);
        let mut frame = self.frame(node, &get)?;
        if let Some(ft) = get("fromto") {
            let n = self.numbers(node, "fromto", &ft)?;
            let &[a0, a1, a2, b0, b1, b2] = n.as_slice() else {
                return Err(self.value(node, "fromto", &ft, "six numbers"));
            };
            // MuJoCo turns z to point from `to` to `from`.
            let d = [a0 - b0, a1 - b1, a2 - b2];
            let half = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt() / 2.0;
            frame.translation = [(a0 + b0) / 2.0, (a1 + b1) / 2.0, (a2 + b2) / 2.0];
            frame.rotation = zaxis(d).ok_or_else(|| self.value(node, "fromto", &ft, "two distinct points"))?;
            match kind.as_str() {
                "capsule" | "cylinder" => size[1] = half,
                // MuJoCo makes the cross-section square (round).
                "box" | "ellipsoid" => (size[1], size[2]) = (size[0], half),
                _ => {}
            }
        }
        Ok((kind, [size[0], size[1], size[2]], frame))
    }

    /// A geom's inertia in its body's frame, from its shape and density (or
    /// mass), MuJoCo's formulas for solids.
    fn geom(&self, node: roxmltree::Node, childclass: &str, body: &str) -> Result<Inertia<f64>, MjcfError> {
        let class = self.class(node, childclass)?;
        let get = |a: &str| self.attribute(node, &class, Kind::Geom, a).map(String::from);
        let (kind, size, frame) = self.geom_frame(node, childclass)?;
        let [a, b, c] = [size[0], size[1], size[2]];
        let pi = std::f64::consts::PI;
        // Volume, and the principal moments per unit mass about the centre.
        let (volume, moments) = match kind.as_str() {
            "sphere" => (4.0 / 3.0 * pi * a.powi(3), [0.4 * a * a; 3]),
            "capsule" => {
                let (height, cylinder, sphere) = (2.0 * b, pi * a * a * 2.0 * b, 4.0 / 3.0 * pi * a.powi(3));
                let v = cylinder + sphere;
                let side = (cylinder * (3.0 * a * a + height * height) / 12.0
                    + sphere * (0.4 * a * a + height * height / 4.0 + 3.0 * height * a / 8.0))
                    / v;
                let axial = (cylinder * a * a / 2.0 + sphere * 0.4 * a * a) / v;
                (v, [side, side, axial])
            }
            "cylinder" => {
                let height = 2.0 * b;
                (
                    pi * a * a * height,
                    [(3.0 * a * a + height * height) / 12.0, (3.0 * a * a + height * height) / 12.0, a * a / 2.0],
                )
            }
            "box" => (8.0 * a * b * c, [(b * b + c * c) / 3.0, (a * a + c * c) / 3.0, (a * a + b * b) / 3.0]),
            "ellipsoid" => {
                (4.0 / 3.0 * pi * a * b * c, [(b * b + c * c) / 5.0, (a * a + c * c) / 5.0, (a * a + b * b) / 5.0])
            }
            other => {
                let what = format!("the inertia of a `{other}` geom in body `{body}` (give the body an <inertial>)");
                return Err(self.at(node, MjcfError::Unsupported { what }));
            }
        };
        let number = |a: &str| -> Result<Option<f64>, MjcfError> {
            match get(a) {
                Some(v) => Ok(self.numbers(node, a, &v)?.first().copied()),
                None => Ok(None),
            }
        };
        let mass = match number("mass")? {
            Some(m) => m,
            None => number("density")?.unwrap_or(1000.0) * volume,
        };
        if !(mass >= 0.0) || !(volume > 0.0) {
            let what = format!("body `{body}`: a geom of no volume or a negative mass");
            return Err(self.at(node, MjcfError::Inertia { what }));
        }
        let about = [[mass * moments[0], 0.0, 0.0], [0.0, mass * moments[1], 0.0], [0.0, 0.0, mass * moments[2]]];
        Ok(Inertia::from_mass_centre(mass, frame.translation, turn(&frame.rotation, &about)))
    }
}

#[derive(Clone, Copy)]
enum Kind {
    Joint,
    Geom,
}

/// The rotation of the quaternion `(x, y, z, w)`, normalized; `None` for
/// a zero one.
fn quaternion(q: [f64; 4]) -> Option<[[f64; 3]; 3]> {
    let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
    (n > 1e-12).then(|| crate::tree::quaternion(q))
}

/// The unit quaternion `(x, y, z, w)` of a rotation, `w ≥ 0`.
fn rotation_quaternion(r: &[[f64; 3]; 3]) -> [f64; 4] {
    let trace = r[0][0] + r[1][1] + r[2][2];
    let q = if trace > 0.0 {
        let s = (trace + 1.0).sqrt() * 2.0;
        [(r[2][1] - r[1][2]) / s, (r[0][2] - r[2][0]) / s, (r[1][0] - r[0][1]) / s, s / 4.0]
    } else if r[0][0] > r[1][1] && r[0][0] > r[2][2] {
        let s = (1.0 + r[0][0] - r[1][1] - r[2][2]).sqrt() * 2.0;
        [s / 4.0, (r[0][1] + r[1][0]) / s, (r[0][2] + r[2][0]) / s, (r[2][1] - r[1][2]) / s]
    } else if r[1][1] > r[2][2] {
        let s = (1.0 + r[1][1] - r[0][0] - r[2][2]).sqrt() * 2.0;
        [(r[0][1] + r[1][0]) / s, s / 4.0, (r[1][2] + r[2][1]) / s, (r[0][2] - r[2][0]) / s]
    } else {
        let s = (1.0 + r[2][2] - r[0][0] - r[1][1]).sqrt() * 2.0;
        [(r[0][2] + r[2][0]) / s, (r[1][2] + r[2][1]) / s, s / 4.0, (r[1][0] - r[0][1]) / s]
    };
    if q[3] < 0.0 {
        q.map(|c| -c)
    } else {
        q
    }
}

/// The rotation by `angle` about `axis` (normalized); `None` for a zero
/// axis.
fn axis_angle(axis: [f64; 3], angle: f64) -> Option<[[f64; 3]; 3]> {
    let n = axis.iter().map(|v| v * v).sum::<f64>().sqrt();
    (n > 1e-12).then(|| crate::tree::axis_angle(axis.map(|v| v / n), angle))
}

/// The frame whose x is `x` and whose y is `y` made perpendicular to it.
fn xyaxes(x: [f64; 3], y: [f64; 3]) -> Option<[[f64; 3]; 3]> {
    let unit = |v: [f64; 3]| {
        let n = v.iter().map(|c| c * c).sum::<f64>().sqrt();
        (n > 1e-12).then(|| v.map(|c| c / n))
    };
    let x = unit(x)?;
    let d = x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
    let y = unit([y[0] - d * x[0], y[1] - d * x[1], y[2] - d * x[2]])?;
    let z = [x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]];
    Some([[x[0], y[0], z[0]], [x[1], y[1], z[1]], [x[2], y[2], z[2]]])
}

/// The smallest rotation taking the z axis to `z`.
fn zaxis(z: [f64; 3]) -> Option<[[f64; 3]; 3]> {
    let n = z.iter().map(|c| c * c).sum::<f64>().sqrt();
    if !(n > 1e-12) {
        return None;
    }
    let z = z.map(|c| c / n);
    // The axis z × e_z' and the angle between them.
    let axis = [-z[1], z[0], 0.0];
    let s = (axis[0] * axis[0] + axis[1] * axis[1]).sqrt();
    if s < 1e-12 {
        return Some(if z[2] > 0.0 { rpy([0.0; 3]) } else { rpy([std::f64::consts::PI, 0.0, 0.0]) });
    }
    axis_angle(axis, s.atan2(z[2]))
}
