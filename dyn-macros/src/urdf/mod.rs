//! `urdf_model!`: a URDF file read at compile time (urdf-rs) and written as
//! the `model!` language, which then takes the ordinary pipeline: the
//! robot gets the same generated API as a hand-written model, derived in
//! the recursive form, with the file's names (a coordinate per moving
//! joint named as the joint, its speed `u_<joint>`, its actuator
//! `tau_<joint>`). The file is read relative to the calling crate's
//! manifest directory and tracked with `include_bytes!`, so editing it
//! rebuilds the crate. A file that does not make a model is a
//! `compile_error!` naming the element and its line, spanning the path.
//!
//! The model: each link's inertial a rigid body at its `<origin>` with its
//! inertia in the inertial frame's axes; a revolute or continuous joint an
//! angle about its axis, a prismatic one a slide along it, a fixed one a
//! weld; joint origins by `xyz` and roll-pitch-yaw; gravity `-g` along the
//! world's z (the constant `g`); each moving joint's actuator acting on the
//! child and reacting on the parent (Pinocchio's `tau`), and its
//! `<dynamics damping>` (a force against its speed, the same pair).

use proc_macro2::{Span, TokenStream};
use quote::quote;
use std::collections::HashMap;
use std::fmt::Write;
use syn::parse::{Parse, ParseStream};
use syn::{Attribute, Ident, LitStr, Token, Visibility};

mod tree;

/// `crate = $crate; #[attrs] vis struct Name, "path"`.
struct Input {
    krate: TokenStream,
    attrs: Vec<Attribute>,
    vis: Visibility,
    name: Ident,
    path: LitStr,
    /// `, floating`: the root link free in the world.
    floating: bool,
    /// `, tree`: the recursions over per-body data ([`tree`]) instead of
    /// derived equations.
    tree: bool,
}

impl Parse for Input {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let krate = crate::parse::runtime_path(input)?;
        let attrs = input.call(Attribute::parse_outer)?;
        let vis: Visibility = input.parse()?;
        if !input.peek(Token![struct]) {
            return Err(input.error("a robot model starts with its name and file: `pub struct Arm, \"arm.urdf\"`"));
        }
        input.parse::<Token![struct]>()?;
        let name: Ident = input.parse()?;
        input.parse::<Token![,]>()?;
        let path: LitStr = input.parse()?;
        let (mut floating, mut tree) = (false, false);
        while input.parse::<Option<Token![,]>>()?.is_some() && !input.is_empty() {
            let option: Ident = input.parse()?;
            match option.to_string().as_str() {
                "floating" => floating = true,
                "tree" => tree = true,
                _ => {
                    let what = "after the file: `floating` frees the root link (a legged robot), `tree` computes by the recursions over per-body data";
                    return Err(syn::Error::new(option.span(), what));
                }
            }
        }
        Ok(Input { krate, attrs, vis, name, path, floating, tree })
    }
}

pub fn expand(input: TokenStream) -> TokenStream {
    let input: Input = match syn::parse2(input) {
        Ok(input) => input,
        Err(e) => return e.to_compile_error(),
    };
    let dir = std::env::var("CARGO_MANIFEST_DIR").unwrap_or_default();
    let file = std::path::Path::new(&dir).join(input.path.value());
    let shown = input.path.value();
    let error = |message: String| syn::Error::new(input.path.span(), message).to_compile_error();
    let text = match std::fs::read_to_string(&file) {
        Ok(text) => text,
        Err(e) => {
            return error(format!("the URDF file `{shown}` could not be read ({e}; the path is relative to {dir})"))
        }
    };
    let written = match written(&text, input.floating) {
        Ok(written) => written,
        Err((line, message)) => {
            let at = line.map(|l| format!(":{l}")).unwrap_or_default();
            return error(format!("{shown}{at}: {message}"));
        }
    };
    let tracked = file.to_string_lossy().into_owned();
    let track = Ident::new(&format!("__RUDY_URDF_{}", input.name.to_string().to_uppercase()), Span::call_site());
    let track = quote! {
        #[doc(hidden)]
        #[allow(dead_code, non_upper_case_globals)]
        const #track: &[u8] = include_bytes!(#tracked);
    };
    if input.tree {
        let mut out = tree::emit(&input, &written.tree, &written.joints, input.floating);
        out.extend(track);
        return out;
    }
    let body = written.body;
    let body: TokenStream = match body.parse() {
        Ok(body) => body,
        Err(e) => return error(format!("the model written from `{shown}` does not tokenize: {e}")),
    };
    let Input { krate, attrs, vis, name, .. } = input;
    let recursive = if attrs.iter().any(|a| a.path().is_ident("method") || a.path().is_ident("recursive")) {
        quote!()
    } else {
        quote!(#[method(recursive)])
    };
    let model = quote! { crate = #krate; #(#attrs)* #recursive #vis struct #name; #body };
    let mut out = crate::expand::expand(model);
    out.extend(track);
    out
}

/// The line (from 1) of the `<element name="name"` in `text`.
fn line_of(text: &str, element: &str, name: &str) -> Option<usize> {
    let mut from = 0;
    while let Some(k) = text[from..].find(&format!("<{element}")) {
        let start = from + k;
        let end = text[start..].find('>').map_or(text.len(), |e| start + e);
        let tag = &text[start..end];
        if tag.contains(&format!("name=\"{name}\"")) || tag.contains(&format!("name='{name}'")) {
            return Some(text[..start].matches('\n').count() + 1);
        }
        from = start + 1;
    }
    None
}

/// A file name as an identifier of the model language (letters, digits
/// and `_`; a leading digit prefixed).
fn ident(name: &str) -> String {
    let mut s: String = name.chars().map(|c| if c.is_ascii_alphanumeric() || c == '_' { c } else { '_' }).collect();
    if s.chars().next().is_none_or(|c| c.is_ascii_digit()) {
        s.insert(0, '_');
    }
    s
}

/// A number as a float literal of the model language.
fn num(x: f64) -> String {
    if x < 0.0 {
        format!("(-{:?})", -x)
    } else {
        format!("{x:?}")
    }
}

fn vector(frame: &str, v: [f64; 3]) -> String {
    format!("{} * {frame}.x + {} * {frame}.y + {} * {frame}.z", num(v[0]), num(v[1]), num(v[2]))
}

type Failure = (Option<usize>, String);

/// A floating root's frame and origin (`base_frame`, `base_origin`).
const FLOATING: &str = "let base_frame = world.orientnew_body_fixed(base_rx, base_ry, base_rz, \"xyz\");
base_frame.set_ang_vel(world, u_base_wx * base_frame.x + u_base_wy * base_frame.y + u_base_wz * base_frame.z);
let base_origin = world_origin.locatenew(base_x * world.x + base_y * world.y + base_z * world.z);
base_origin.set_vel(world, u_base_vx * world.x + u_base_vy * world.y + u_base_vz * world.z);
";

/// The `model!` body of the robot in `text` (after `struct Name;`).
/// What the walk wrote: the `model!` body, the same robot as per-body
/// numbers, and the moving joints' identifiers.
struct Written {
    body: String,
    tree: Vec<tree::TreeBody>,
    joints: Vec<String>,
}

#[cfg(test)]
fn model_text(text: &str, floating: bool) -> Result<String, Failure> {
    written(text, floating).map(|w| w.body)
}

fn written(text: &str, floating: bool) -> Result<Written, Failure> {
    let robot = urdf_rs::read_from_string(text).map_err(|e| (None, format!("the URDF could not be read: {e}")))?;
    let links: HashMap<&str, &urdf_rs::Link> = robot.links.iter().map(|l| (l.name.as_str(), l)).collect();
    let mut parent_of: HashMap<&str, &str> = HashMap::new();
    for j in &robot.joints {
        let line = || line_of(text, "joint", &j.name);
        for link in [&j.parent.link, &j.child.link] {
            if !links.contains_key(link.as_str()) {
                return Err((line(), format!("joint `{}` names link `{link}`, which is not in the file", j.name)));
            }
        }
        if let Some(other) = parent_of.insert(&j.child.link, &j.name) {
            let what =
                format!("link `{}` is the child of joints `{other}` and `{}` (a closed loop)", j.child.link, j.name);
            return Err((line(), what));
        }
        let kind = match j.joint_type {
            urdf_rs::JointType::Floating => "floating",
            urdf_rs::JointType::Planar => "planar",
            urdf_rs::JointType::Spherical => "spherical",
            _ => continue,
        };
        let what = format!(
            "joint `{}` is {kind}: `urdf_model!` takes revolute, continuous, prismatic and fixed joints",
            j.name
        );
        return Err((line(), what));
    }
    let roots: Vec<&str> = robot.links.iter().map(|l| l.name.as_str()).filter(|l| !parent_of.contains_key(l)).collect();
    let [root] = roots.as_slice() else {
        return Err((None, format!("the URDF is not a tree: it has {} roots ({})", roots.len(), roots.join(", "))));
    };
    let mut w = Writer {
        robot: &robot,
        links: &links,
        text,
        statements: String::new(),
        joints: Vec::new(),
        names: HashMap::new(),
        tree: Vec::new(),
    };
    w.statements.push_str("let world = ReferenceFrame::newtonian();\nlet world_origin = Point::fixed_in(world);\n");
    let identity = Pose { rotation: IDENTITY, translation: [0.0; 3] };
    let mut base = String::new();
    if floating {
        // The root's position in the world and its body-fixed x-y-z angles;
        // its velocity in the world's axes, its angular velocity in its own.
        w.statements.push_str(FLOATING);
        w.tree.push(tree::TreeBody::free());
        w.link(root, "base_frame", "base_origin", identity, Some(0))?;
        let k = "u_base_vx == base_x.dt(); u_base_vy == base_y.dt(); u_base_vz == base_z.dt(); \
                 u_base_wx == cos(base_ry) * cos(base_rz) * base_rx.dt() + sin(base_rz) * base_ry.dt(); \
                 u_base_wy == -cos(base_ry) * sin(base_rz) * base_rx.dt() + cos(base_rz) * base_ry.dt(); \
                 u_base_wz == sin(base_ry) * base_rx.dt() + base_rz.dt();";
        base.push_str(k);
    } else {
        w.link(root, "world", "world_origin", identity, None)?;
    }
    w.statements.push_str("gravity(-g * world.z);\n");
    if w.joints.is_empty() {
        return Err((None, "the robot has no moving joint".into()));
    }
    let list = |prefix: &str| w.joints.iter().map(|j| format!("{prefix}{j}")).collect::<Vec<_>>().join(", ");
    let (base_q, base_u) = match floating {
        true => (
            "base_x, base_y, base_z, base_rx, base_ry, base_rz, ",
            "u_base_vx, u_base_vy, u_base_vz, u_base_wx, u_base_wy, u_base_wz, ",
        ),
        false => ("", ""),
    };
    let mut out = String::new();
    let _ = writeln!(out, "constants {{ g }}");
    let _ = writeln!(out, "specified {{ {} }}", list("tau_"));
    let _ = writeln!(out, "coordinates {{ {base_q}{} }}", list(""));
    let _ = writeln!(out, "speeds {{ {base_u}{} }}", list("u_"));
    let kinematics: Vec<String> = w.joints.iter().map(|j| format!("u_{j} == {j}.dt();")).collect();
    let _ = writeln!(out, "kinematics {{ {base} {} }}", kinematics.join(" "));
    out.push_str(&w.statements);
    Ok(Written { body: out, tree: w.tree, joints: w.joints })
}

struct Writer<'a> {
    robot: &'a urdf_rs::Robot,
    links: &'a HashMap<&'a str, &'a urdf_rs::Link>,
    text: &'a str,
    statements: String,
    joints: Vec<String>,
    /// Identifiers taken, with the file's names they stand for.
    names: HashMap<String, String>,
    /// The same tree as numbers, for the per-body form ([`tree`]).
    tree: Vec<tree::TreeBody>,
}

/// A rotation (row-major) and a translation: a link's frame in its body's.
#[derive(Clone, Copy)]
struct Pose {
    rotation: [[f64; 3]; 3],
    translation: [f64; 3],
}

const IDENTITY: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

fn mul(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let mut out = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            out[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    out
}

fn apply(a: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|i| (0..3).map(|k| a[i][k] * v[k]).sum())
}

/// URDF's roll-pitch-yaw: `Rz(yaw) Ry(pitch) Rx(roll)`.
fn rpy([r, p, y]: [f64; 3]) -> [[f64; 3]; 3] {
    let (sr, cr) = r.sin_cos();
    let (sp, cp) = p.sin_cos();
    let (sy, cy) = y.sin_cos();
    let x = [[1.0, 0.0, 0.0], [0.0, cr, -sr], [0.0, sr, cr]];
    let yy = [[cp, 0.0, sp], [0.0, 1.0, 0.0], [-sp, 0.0, cp]];
    let z = [[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]];
    mul(&z, &mul(&yy, &x))
}

impl Pose {
    /// `self` then `child` (the child's pose in `self`'s parent).
    fn then(&self, child: &Pose) -> Pose {
        let t = apply(&self.rotation, child.translation);
        Pose {
            rotation: mul(&self.rotation, &child.rotation),
            translation: [0, 1, 2].map(|i| t[i] + self.translation[i]),
        }
    }
}

fn pose(p: &urdf_rs::Pose) -> Pose {
    Pose { rotation: rpy(p.rpy.0), translation: p.xyz.0 }
}

impl Writer<'_> {
    /// A fresh identifier for the file's `name` (its sanitized form, which
    /// two names must not share).
    fn name(&mut self, prefix: &str, name: &str, element: &str) -> Result<String, Failure> {
        let id = format!("{prefix}{}", ident(name));
        if let Some(other) = self.names.insert(id.clone(), name.into()) {
            let what = format!("`{name}` and `{other}` are both `{id}` as identifiers: rename one");
            return Err((line_of(self.text, element, name), what));
        }
        Ok(id)
    }

    /// The link `name`, whose frame is `offset` in the body frame `frame`
    /// with origin `origin` (variables of the model): its inertial a rigid
    /// body of that frame, its moving joints new body frames, each turned
    /// from `frame` about its axis (the joint frames' constant turns folded
    /// into the numbers, as the recursive form wants a body's frame
    /// oriented from its parent's), then its children, each link's joints
    /// by name (Pinocchio's order).
    fn link(
        &mut self,
        name: &str,
        frame: &str,
        origin: &str,
        offset: Pose,
        body: Option<usize>,
    ) -> Result<(), Failure> {
        let link = self.links[name];
        let i = &link.inertial;
        if i.mass.value < 0.0 || [i.inertia.ixx, i.inertia.iyy, i.inertia.izz].iter().any(|&d| d < 0.0) {
            let what = format!("link `{name}` has an inertial no body has (a negative mass or moment of inertia)");
            return Err((line_of(self.text, "link", name), what));
        }
        let id = self.name("link_", name, "link")?;
        if i.mass.value > 0.0 {
            let at = offset.then(&pose(&i.origin));
            let t = &i.inertia;
            let principal = [[t.ixx, t.ixy, t.ixz], [t.ixy, t.iyy, t.iyz], [t.ixz, t.iyz, t.izz]];
            let r = at.rotation;
            let rt = [[r[0][0], r[1][0], r[2][0]], [r[0][1], r[1][1], r[2][1]], [r[0][2], r[1][2], r[2][2]]];
            let m = mul(&mul(&r, &principal), &rt);
            let inertia = [m[0][0], m[1][1], m[2][2], m[0][1], m[1][2], m[2][0]].map(num).join(", ");
            if let Some(b) = body {
                self.tree[b].add_mass(i.mass.value, at.translation, &m);
            }
            let s = &mut self.statements;
            let _ = writeln!(s, "let {id}_com = {origin}.locatenew({});", vector(frame, at.translation));
            let _ = writeln!(s, "{id}_com.v2pt_theory({origin}, world, {frame});");
            let _ =
                writeln!(s, "RigidBody::new({id}_com, {frame}, {}, inertia({frame}, {inertia}));", num(i.mass.value));
        }
        let mut children: Vec<&urdf_rs::Joint> = self.robot.joints.iter().filter(|j| j.parent.link == name).collect();
        children.sort_by(|a, b| a.name.cmp(&b.name));
        for j in children {
            let line = line_of(self.text, "joint", &j.name);
            let at = offset.then(&pose(&j.origin));
            if j.joint_type == urdf_rs::JointType::Fixed {
                self.link(&j.child.link, frame, origin, at, body)?;
                continue;
            }
            let jid = self.name("joint_", &j.name, "joint")?;
            let a = j.axis.xyz.0;
            let norm = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
            // Also refuses a NaN length.
            if norm.is_nan() || norm <= 1e-12 {
                return Err((line, format!("joint `{}` has an axis of zero length", j.name)));
            }
            let turned = apply(&at.rotation, a.map(|c| c / norm));
            let axis = vector(frame, turned);
            let q = self.coordinate(&j.name, line)?;
            let prismatic = j.joint_type == urdf_rs::JointType::Prismatic;
            let damping = j.dynamics.as_ref().map_or(0.0, |d| d.damping);
            let new = self.tree.len();
            self.tree.push(tree::TreeBody::joint(body, at.translation, turned, prismatic, damping, &self.tree));
            let s = &mut self.statements;
            let _ = writeln!(s, "let {jid}_origin = {origin}.locatenew({});", vector(frame, at.translation));
            let _ = writeln!(s, "{jid}_origin.v2pt_theory({origin}, world, {frame});");
            // The child's frame is the new body frame turned by the joint
            // frame's constant rotation.
            let below = Pose { rotation: at.rotation, translation: [0.0; 3] };
            let (child_frame, child_origin) = match j.joint_type {
                urdf_rs::JointType::Prismatic => {
                    let _ = writeln!(s, "let {jid}_body = {frame}.orientnew_axis(0.0, {frame}.z);");
                    let _ = writeln!(s, "let {jid}_slider = {jid}_origin.locatenew({q} * ({axis}));");
                    let _ = writeln!(s, "{jid}_slider.set_vel({frame}, u_{q} * ({axis}));");
                    let _ = writeln!(s, "{jid}_slider.v1pt_theory({jid}_origin, world, {frame});");
                    let _ = writeln!(s, "load({jid}_slider, tau_{q} * ({axis}));");
                    let _ = writeln!(s, "load({jid}_origin, -tau_{q} * ({axis}));");
                    if damping != 0.0 {
                        let d = num(damping);
                        let _ = writeln!(s, "load({jid}_slider, -({d} * u_{q}) * ({axis}));");
                        let _ = writeln!(s, "load({jid}_origin, ({d} * u_{q}) * ({axis}));");
                    }
                    (format!("{jid}_body"), format!("{jid}_slider"))
                }
                _ => {
                    let _ = writeln!(s, "let {jid}_body = {frame}.orientnew_axis({q}, {axis});");
                    let _ = writeln!(s, "{jid}_body.set_ang_vel({frame}, u_{q} * ({axis}));");
                    let _ = writeln!(s, "load({jid}_body, tau_{q} * ({axis}));");
                    let _ = writeln!(s, "load({frame}, -tau_{q} * ({axis}));");
                    if damping != 0.0 {
                        let d = num(damping);
                        let _ = writeln!(s, "load({jid}_body, -({d} * u_{q}) * ({axis}));");
                        let _ = writeln!(s, "load({frame}, ({d} * u_{q}) * ({axis}));");
                    }
                    (format!("{jid}_body"), format!("{jid}_origin"))
                }
            };
            self.link(&j.child.link, &child_frame, &child_origin, below, Some(new))?;
        }
        Ok(())
    }

    /// A coordinate for the moving joint `name`: its identifier.
    fn coordinate(&mut self, name: &str, line: Option<usize>) -> Result<String, Failure> {
        let id = ident(name);
        let base = ["base_x", "base_y", "base_z", "base_rx", "base_ry", "base_rz"];
        if syn::parse_str::<Ident>(&id).is_err() || id == "g" || base.contains(&id.as_str()) {
            let what = format!(
                "joint `{name}` cannot name a coordinate (`{id}` is a Rust keyword, the constant `g` or a floating base's)"
            );
            return Err((line, what));
        }
        self.joints.push(id.clone());
        Ok(id)
    }
}

#[cfg(test)]
mod tests {
    use super::model_text;

    fn error(text: &str) -> String {
        match model_text(text, false) {
            Ok(_) => String::new(),
            Err((line, message)) => format!("{}: {message}", line.map_or("-".into(), |l| l.to_string())),
        }
    }

    const BODY: &str =
        r#"<inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>"#;

    fn robot(joint: &str) -> String {
        format!("<robot name=\"r\">\n<link name=\"a\"/>\n<link name=\"b\">{BODY}</link>\n{joint}\n</robot>")
    }

    /// Each mistake of a file is named with its element and line (the
    /// macro reports it at the path's span).
    #[test]
    fn bad_files_are_errors_at_their_lines() {
        assert!(error("<robot name=").starts_with("-: the URDF could not be read"));
        let planar = r#"<joint name="j" type="planar"><parent link="a"/><child link="b"/></joint>"#;
        assert_eq!(
            error(&robot(planar)),
            "4: joint `j` is planar: `urdf_model!` takes revolute, continuous, prismatic and fixed joints"
        );
        let missing = r#"<joint name="j" type="revolute"><parent link="a"/><child link="c"/><limit effort="1" velocity="1"/></joint>"#;
        assert_eq!(error(&robot(missing)), "4: joint `j` names link `c`, which is not in the file");
        let axis = r#"<joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 0"/><limit effort="1" velocity="1"/></joint>"#;
        assert_eq!(error(&robot(axis)), "4: joint `j` has an axis of zero length");
        let keyword = r#"<joint name="type" type="revolute"><parent link="a"/><child link="b"/><limit effort="1" velocity="1"/></joint>"#;
        assert_eq!(
            error(&robot(keyword)),
            "4: joint `type` cannot name a coordinate (`type` is a Rust keyword, the constant `g` or a floating base's)"
        );
        let fixed = r#"<joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint>"#;
        assert_eq!(error(&robot(fixed)), "-: the robot has no moving joint");
    }

    /// A revolute joint turned by roll-pitch-yaw: one body frame turned
    /// about the axis carried into the parent's axes, no constant frame in
    /// between (the recursive form's shape).
    #[test]
    fn joint_frames_fold_into_the_bodies() {
        let joint = r#"<joint name="j" type="revolute"><origin xyz="0 0 1" rpy="1.5707963267948966 0 0"/><parent link="a"/><child link="b"/><axis xyz="0 0 1"/><limit effort="1" velocity="1"/></joint>"#;
        let text = model_text(&robot(joint), false).unwrap();
        assert!(text.contains("coordinates { j }"), "{text}");
        // z turned by 90° about x is -y.
        assert!(text.contains("let joint_j_body = world.orientnew_axis(j, 0.0 * world.x + (-1.0) * world.y"), "{text}");
    }
}
