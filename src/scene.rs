//! A model's visuals over a trajectory, written as a glTF 2.0 binary (`.glb`:
//! a mesh per shape and a node animation of each shape's pose), which
//! Blender, three.js and any glTF viewer open.

use crate::output::at;
use crate::viz::{mesh, Mesh, Shape, VisualInfo};
use dyn_runtime::{Model, StateVector, Trajectory};
use std::fmt::Write as _;
use std::path::Path;

/// One shape with its mesh.
#[derive(Clone, Debug)]
pub struct SceneShape {
    /// Its name, shape, color and material as `visuals { .. }` declared them.
    pub info: VisualInfo,
    /// Its dimensions in [`Shape::dimension_names`]'s order, in the model's
    /// length unit (zero past the shape's count).
    pub dimensions: [f64; 3],
    /// The triangles drawn for it, in its own frame ([`mesh`]).
    pub mesh: Mesh,
}

/// A camera or light of `visuals { .. }` with its pose at every sample.
#[derive(Clone, Debug)]
pub struct SceneView {
    /// Its name and kind as `visuals { .. }` declared them.
    pub info: VisualInfo,
    /// A perspective camera's field of view (degrees), near and far; an
    /// orthographic one's near and far.
    pub dimensions: [f64; 3],
    /// Its column-major 4x4 pose at each of the scene's times.
    pub poses: Vec<[f32; 16]>,
}

/// The shapes, cameras and lights of a model's `visuals { .. }` and their
/// poses at every sample of a trajectory.
#[derive(Clone, Debug)]
pub struct Scene {
    /// The shapes drawn (every visual but the cameras and lights), in
    /// declaration order; `poses[k][i]` is shape `i`'s.
    pub shapes: Vec<SceneShape>,
    /// The cameras, in declaration order.
    pub cameras: Vec<SceneView>,
    /// The lights, in declaration order.
    pub lights: Vec<SceneView>,
    /// The trajectory's times.
    pub times: Vec<f64>,
    /// `poses[k][i]`: shape `i`'s column-major 4x4 at `times[k]`.
    pub poses: Vec<Vec<[f32; 16]>>,
}

impl Scene {
    /// The scene of `model`'s visuals along `trajectory` (specifieds at zero:
    /// a shape's pose depends on the state).
    pub fn new<M: Model>(model: &M, constants: &M::Constants, trajectory: &Trajectory<M>) -> Scene {
        Self::with_specifieds(model, constants, trajectory, |_| M::Specifieds::from(M::SpecifiedVector::zeros()))
    }

    /// The scene with the specifieds at each sample time from `specifieds`
    /// (the ones the run used), for shapes placed by them (a rocket's flame
    /// while it burns).
    pub fn with_specifieds<M: Model>(
        model: &M,
        constants: &M::Constants,
        trajectory: &Trajectory<M>,
        specifieds: impl Fn(f64) -> M::Specifieds,
    ) -> Scene {
        let n = M::VISUALS.len();
        let mut dims = vec![[0.0; 3]; n];
        model.visual_dimensions(constants, &mut dims);
        let all: Vec<Vec<[f32; 16]>> = trajectory
            .states()
            .iter()
            .zip(trajectory.times())
            .map(|(x, &t)| {
                let mut out = vec![[0.0f32; 16]; n];
                model.visual_transforms(x, &specifieds(t), constants, &mut out);
                out
            })
            .collect();
        let (mut shapes, mut cameras, mut lights, mut drawn) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for (i, (info, d)) in M::VISUALS.iter().zip(&dims).enumerate() {
            let view = || SceneView { info: *info, dimensions: *d, poses: all.iter().map(|p| p[i]).collect() };
            if info.shape.is_camera() {
                cameras.push(view());
            } else if info.shape.is_light() {
                lights.push(view());
            } else if let Some(mesh) = mesh(info, d) {
                shapes.push(SceneShape { info: *info, dimensions: *d, mesh });
                drawn.push(i);
            }
        }
        let poses = all.iter().map(|p| drawn.iter().map(|&i| p[i]).collect()).collect();
        Scene { shapes, cameras, lights, times: trajectory.times().to_vec(), poses }
    }

    /// The scene as a glTF 2.0 binary. Animation times start at 0 (the
    /// trajectory's first time is in the asset's `extras.start_time`).
    pub fn glb(&self) -> Vec<u8> {
        let mut bin = Vec::new();
        let mut views = String::new();
        let mut accessors = String::new();
        let mut view_count = 0;
        // A buffer view of `data` (and an accessor on it).
        let mut push = |bin: &mut Vec<u8>, data: &[u8], target: Option<u32>| -> usize {
            while !bin.len().is_multiple_of(4) {
                bin.push(0);
            }
            let offset = bin.len();
            bin.extend_from_slice(data);
            let target = target.map(|t| format!(",\"target\":{t}")).unwrap_or_default();
            let _ = write!(
                views,
                "{}{{\"buffer\":0,\"byteOffset\":{offset},\"byteLength\":{}{target}}}",
                if view_count > 0 { "," } else { "" },
                data.len()
            );
            view_count += 1;
            view_count - 1
        };
        let mut accessor_count = 0;
        let mut accessor = |accessors: &mut String,
                            view: usize,
                            component: u32,
                            count: usize,
                            kind: &str,
                            bounds: Option<(Vec<f32>, Vec<f32>)>|
         -> usize {
            let bounds = bounds
                .map(|(lo, hi)| format!(",\"min\":{},\"max\":{}", json_floats(&lo), json_floats(&hi)))
                .unwrap_or_default();
            let _ = write!(
                accessors,
                "{}{{\"bufferView\":{view},\"componentType\":{component},\"count\":{count},\"type\":\"{kind}\"{bounds}}}",
                if accessor_count > 0 { "," } else { "" }
            );
            accessor_count += 1;
            accessor_count - 1
        };
        const FLOAT: u32 = 5126;
        const UINT: u32 = 5125;
        let (mut meshes, mut nodes, mut materials) = (String::new(), String::new(), String::new());
        for (i, s) in self.shapes.iter().enumerate() {
            let m = &s.mesh;
            let (lo, hi) = m.bounds();
            let pv = push(&mut bin, &f32_bytes(m.positions.iter().flatten()), Some(34962));
            let pa = accessor(&mut accessors, pv, FLOAT, m.positions.len(), "VEC3", Some((lo.to_vec(), hi.to_vec())));
            let nv = push(&mut bin, &f32_bytes(m.normals.iter().flatten()), Some(34962));
            let na = accessor(&mut accessors, nv, FLOAT, m.normals.len(), "VEC3", None);
            let iv = push(&mut bin, &u32_bytes(&m.indices), Some(34963));
            let ia = accessor(&mut accessors, iv, UINT, m.indices.len(), "SCALAR", None);
            let sep = if i > 0 { "," } else { "" };
            let name = json_string(s.info.name);
            let _ = write!(
                meshes,
                "{sep}{{\"name\":{name},\"primitives\":[{{\"attributes\":{{\"POSITION\":{pa},\"NORMAL\":{na}}},\"indices\":{ia},\"material\":{i}}}]}}"
            );
            let c = linear_rgb(s.info.color);
            // PyDy's materials as metal and roughness.
            let (metal, rough) = match s.info.material {
                "metal" => (1.0, 0.35),
                "foil" => (1.0, 0.15),
                "water" => (0.0, 0.05),
                "dirt" | "grass" => (0.0, 1.0),
                _ => (0.0, 0.8),
            };
            let _ = write!(
                materials,
                "{sep}{{\"name\":{},\"pbrMetallicRoughness\":{{\"baseColorFactor\":[{},{},{},1.0],\"metallicFactor\":{metal},\"roughnessFactor\":{rough}}}}}",
                json_string(&format!("{} ({})", s.info.color, s.info.material)),
                c[0],
                c[1],
                c[2]
            );
            let (t, r) = pose_trs(self.poses.first().map(|p| p[i]).unwrap_or(IDENTITY));
            let _ = write!(
                nodes,
                "{sep}{{\"name\":{name},\"mesh\":{i},\"translation\":{},\"rotation\":{}}}",
                json_floats(&t),
                json_floats(&r)
            );
        }
        // Cameras: glTF's look along their local -z, as three.js's and PyDy's.
        let mut cameras = String::new();
        for (c, cam) in self.cameras.iter().enumerate() {
            let sep = if c > 0 { "," } else { "" };
            let d = cam.dimensions;
            if cam.info.shape == Shape::PerspectiveCamera {
                let _ = write!(
                    cameras,
                    "{sep}{{\"name\":{},\"type\":\"perspective\",\"perspective\":{{\"yfov\":{},\"znear\":{},\"zfar\":{}}}}}",
                    json_string(cam.info.name),
                    d[0].to_radians(),
                    d[1],
                    d[2]
                );
            } else {
                let _ = write!(
                    cameras,
                    "{sep}{{\"name\":{},\"type\":\"orthographic\",\"orthographic\":{{\"xmag\":1.0,\"ymag\":1.0,\"znear\":{},\"zfar\":{}}}}}",
                    json_string(cam.info.name),
                    d[0],
                    d[1]
                );
            }
            let (t, r) = pose_trs(cam.poses.first().copied().unwrap_or(IDENTITY));
            let _ = write!(
                nodes,
                "{}{{\"name\":{},\"camera\":{c},\"translation\":{},\"rotation\":{}}}",
                if self.shapes.is_empty() && c == 0 { "" } else { "," },
                json_string(cam.info.name),
                json_floats(&t),
                json_floats(&r)
            );
        }
        // Every animated node's poses over time: the shapes, then the cameras.
        let tracks: Vec<Vec<[f32; 16]>> = (0..self.shapes.len())
            .map(|i| self.poses.iter().map(|p| p[i]).collect())
            .chain(self.cameras.iter().map(|c| c.poses.clone()))
            .collect();
        // The animation: one sampler pair per node over shared times.
        let t0 = self.times.first().copied().unwrap_or(0.0);
        let times: Vec<f32> = self.times.iter().map(|t| (t - t0) as f32).collect();
        let mut animation = String::new();
        if self.times.len() > 1 && !tracks.is_empty() {
            let tv = push(&mut bin, &f32_bytes(times.iter()), None);
            let ta = accessor(
                &mut accessors,
                tv,
                FLOAT,
                times.len(),
                "SCALAR",
                Some((vec![times[0]], vec![*times.last().expect("more than one")])),
            );
            let (mut channels, mut samplers) = (String::new(), String::new());
            for (i, track) in tracks.iter().enumerate() {
                let mut trans = Vec::with_capacity(3 * times.len());
                let mut rots: Vec<f32> = Vec::with_capacity(4 * times.len());
                let mut previous = [0.0f32, 0.0, 0.0, 1.0];
                for &pose in track {
                    let (t, mut r) = pose_trs(pose);
                    // The shorter way round for linear interpolation.
                    if r.iter().zip(&previous).map(|(a, b)| a * b).sum::<f32>() < 0.0 {
                        r = r.map(|c| -c);
                    }
                    previous = r;
                    trans.extend(t);
                    rots.extend(r);
                }
                let xv = push(&mut bin, &f32_bytes(trans.iter()), None);
                let xa = accessor(&mut accessors, xv, FLOAT, times.len(), "VEC3", None);
                let rv = push(&mut bin, &f32_bytes(rots.iter()), None);
                let ra = accessor(&mut accessors, rv, FLOAT, times.len(), "VEC4", None);
                let sep = if i > 0 { "," } else { "" };
                let (s0, s1) = (2 * i, 2 * i + 1);
                let _ = write!(
                    channels,
                    "{sep}{{\"sampler\":{s0},\"target\":{{\"node\":{i},\"path\":\"translation\"}}}},{{\"sampler\":{s1},\"target\":{{\"node\":{i},\"path\":\"rotation\"}}}}"
                );
                let _ = write!(
                    samplers,
                    "{sep}{{\"input\":{ta},\"output\":{xa},\"interpolation\":\"LINEAR\"}},{{\"input\":{ta},\"output\":{ra},\"interpolation\":\"LINEAR\"}}"
                );
            }
            animation = format!(
                ",\"animations\":[{{\"name\":\"trajectory\",\"channels\":[{channels}],\"samplers\":[{samplers}]}}]"
            );
        }
        while !bin.len().is_multiple_of(4) {
            bin.push(0);
        }
        let node_list = (0..tracks.len()).map(|i| i.to_string()).collect::<Vec<_>>().join(",");
        let optional =
            |key: &str, items: &str| if items.is_empty() { String::new() } else { format!(",\"{key}\":[{items}]") };
        let mut json = format!(
            "{{\"asset\":{{\"version\":\"2.0\",\"generator\":\"rudy\",\"extras\":{{\"start_time\":{t0}}}}},\"scene\":0,\"scenes\":[{{\"nodes\":[{node_list}]}}],\"nodes\":[{nodes}]{}{}{},\"accessors\":[{accessors}],\"bufferViews\":[{views}],\"buffers\":[{{\"byteLength\":{}}}]{animation}}}",
            optional("meshes", &meshes),
            optional("materials", &materials),
            optional("cameras", &cameras),
            bin.len()
        );
        if tracks.is_empty() {
            // glTF allows no empty arrays: a scene without shapes is bare.
            json = "{\"asset\":{\"version\":\"2.0\",\"generator\":\"rudy\"},\"scene\":0,\"scenes\":[{}]}".to_string();
            bin.clear();
        }
        while !json.len().is_multiple_of(4) {
            json.push(' ');
        }
        let mut out = Vec::with_capacity(28 + json.len() + bin.len());
        let total = 12 + 8 + json.len() + if bin.is_empty() { 0 } else { 8 + bin.len() };
        out.extend(0x4654_6C67u32.to_le_bytes());
        out.extend(2u32.to_le_bytes());
        out.extend((total as u32).to_le_bytes());
        out.extend((json.len() as u32).to_le_bytes());
        out.extend(0x4E4F_534Au32.to_le_bytes());
        out.extend(json.as_bytes());
        if !bin.is_empty() {
            out.extend((bin.len() as u32).to_le_bytes());
            out.extend(0x004E_4942u32.to_le_bytes());
            out.extend(&bin);
        }
        out
    }

    /// PyDy's two visualization files, as `Scene.generate_visualization_json_system`
    /// writes them: `(scene description, simulation data)`, the first naming
    /// the second as `{prefix}_simulation_data.json`. Shapes keep PyDy's
    /// geometry attribute names; the default camera (perspective, fov 45,
    /// near 1, far 1000) and light (white) sit 10 units along the Newtonian
    /// z axis from the origin, as PyDy places them. `constant_map` is empty:
    /// the dimensions are already numbers.
    pub fn pydy_json(&self, prefix: &str) -> (String, String) {
        let n = self.times.len().max(1);
        let (t0, t1) = (self.times.first().copied().unwrap_or(0.0), self.times.last().copied().unwrap_or(0.0));
        let dt = if n > 1 { (t1 - t0) / (n - 1) as f64 } else { 1.0 / 30.0 };
        let mut camera = IDENTITY;
        camera[14] = 10.0;
        let matrix = |m: &[f32; 16]| json_floats(m);
        let mut objects = Vec::new();
        let mut simulation = Vec::new();
        for (i, s) in self.shapes.iter().enumerate() {
            let id = 1000 + i;
            let names = s.info.shape.dimension_names();
            let mut geometry: String =
                names.iter().zip(s.dimensions).map(|(k, v)| format!(",\"{k}\":{v}")).collect::<Vec<_>>().concat();
            if s.info.shape == Shape::Tube {
                let points: Vec<String> = s.info.path.iter().map(|p| format!("[{},{},{}]", p[0], p[1], p[2])).collect();
                geometry.push_str(&format!(",\"points\":[{}]", points.join(",")));
            }
            let first = self.poses.first().map(|p| p[i]).unwrap_or(IDENTITY);
            objects.push(format!(
                "\"{id}\":{{\"name\":{},\"color\":{},\"material\":{},\"type\":\"{}\"{geometry},\"reference_frame_name\":{},\"simulation_id\":{id},\"init_orientation\":{}}}",
                json_string(s.info.name),
                json_string(s.info.color),
                json_string(s.info.material),
                s.info.shape.name(),
                json_string(s.info.name),
                matrix(&first)
            ));
            let track: Vec<String> = self.poses.iter().map(|p| matrix(&p[i])).collect();
            simulation.push(format!("\"{id}\":[{}]", track.join(",")));
        }
        // The model's cameras and lights, or PyDy's defaults.
        let fixed: Vec<[f32; 16]> = vec![camera; n];
        let default_camera = SceneView {
            info: VisualInfo {
                name: "DefaultCamera",
                shape: Shape::PerspectiveCamera,
                color: "white",
                material: "default",
                path: &[],
            },
            dimensions: [45.0, 1.0, 1000.0],
            poses: fixed.clone(),
        };
        let default_light = SceneView {
            info: VisualInfo {
                name: "DefaultLight",
                shape: Shape::PointLight,
                color: "white",
                material: "default",
                path: &[],
            },
            dimensions: [0.0; 3],
            poses: fixed,
        };
        let cameras = if self.cameras.is_empty() { vec![default_camera] } else { self.cameras.clone() };
        let lights = if self.lights.is_empty() { vec![default_light] } else { self.lights.clone() };
        let mut camera_entries = Vec::new();
        for (c, cam) in cameras.iter().enumerate() {
            let id = 1 + c;
            let init = matrix(cam.poses.first().unwrap_or(&IDENTITY));
            let d = cam.dimensions;
            let constants = if cam.info.shape == Shape::PerspectiveCamera {
                format!("\"fov\":{},\"near\":{},\"far\":{}", d[0], d[1], d[2])
            } else {
                format!("\"near\":{},\"far\":{}", d[0], d[1])
            };
            camera_entries.push(format!(
                "\"{id}\":{{\"name\":{},\"reference_frame_name\":\"N\",\"simulation_id\":{id},\"init_orientation\":{init},\"type\":\"{}\",{constants}}}",
                json_string(cam.info.name),
                cam.info.shape.name()
            ));
            let track: Vec<String> = cam.poses.iter().map(&matrix).collect();
            simulation.push(format!("\"{id}\":[{}]", track.join(",")));
        }
        let mut light_entries = Vec::new();
        for (l, light) in lights.iter().enumerate() {
            let id = 500 + l;
            let init = matrix(light.poses.first().unwrap_or(&IDENTITY));
            light_entries.push(format!(
                "\"{id}\":{{\"name\":{},\"type\":\"PointLight\",\"color\":{},\"simulation_id\":{id},\"init_orientation\":{init}}}",
                json_string(light.info.name),
                json_string(light.info.color)
            ));
            let track: Vec<String> = light.poses.iter().map(&matrix).collect();
            simulation.push(format!("\"{id}\":[{}]", track.join(",")));
        }
        let scene = format!(
            "{{\"source\":\"PyDy\",\"name\":{},\"newtonian_frame\":\"N\",\"workspaceSize\":0.2,\"objects\":{{{}}},\"cameras\":{{{}}},\"lights\":{{{}}},\"simulationData\":{},\"timeDelta\":{dt},\"startTime\":{t0},\"fps\":30,\"speedup\":{},\"timeSteps\":{n},\"constant_map\":{{}}}}",
            json_string(prefix),
            objects.join(","),
            camera_entries.join(","),
            light_entries.join(","),
            json_string(&format!("{prefix}_simulation_data.json")),
            30.0 * dt
        );
        (scene, format!("{{{}}}", simulation.join(",")))
    }

    /// Writes [`Scene::pydy_json`] into `dir` as `{prefix}_scene_desc.json`
    /// and `{prefix}_simulation_data.json`; returns their paths.
    pub fn write_pydy_json(
        &self,
        dir: impl AsRef<Path>,
        prefix: &str,
    ) -> std::io::Result<(std::path::PathBuf, std::path::PathBuf)> {
        let dir = dir.as_ref();
        std::fs::create_dir_all(dir).map_err(|e| at(dir, e))?;
        let (scene, simulation) = self.pydy_json(prefix);
        let (a, b) =
            (dir.join(format!("{prefix}_scene_desc.json")), dir.join(format!("{prefix}_simulation_data.json")));
        std::fs::write(&a, scene).map_err(|e| at(&a, e))?;
        std::fs::write(&b, simulation).map_err(|e| at(&b, e))?;
        Ok((a, b))
    }

    /// One self-contained HTML page that plays the scene (this crate's own
    /// WebGL2 viewer, the scene's data inlined: no network access at view
    /// time): play, pause, stop, loop, a time slider showing the
    /// trajectory's real time, drag to rotate and wheel to zoom, axes arrows
    /// of `axes_length` (0: none), "show model" with the scene description
    /// to copy or download, and "edit objects" (color, material,
    /// dimensions).
    pub fn html(&self, title: &str, axes_length: f64) -> String {
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for poses in &self.poses {
            for (p, shape) in poses.iter().zip(&self.shapes) {
                let (mlo, mhi) = shape.mesh.bounds();
                let reach = (0..3).map(|k| (mhi[k] - mlo[k]) as f64).fold(0.0, f64::max) / 2.0;
                for k in 0..3 {
                    lo[k] = lo[k].min(p[12 + k] as f64 - reach);
                    hi[k] = hi[k].max(p[12 + k] as f64 + reach);
                }
            }
        }
        if !lo[0].is_finite() {
            (lo, hi) = ([-1.0; 3], [1.0; 3]);
        }
        let centre: Vec<f32> = (0..3).map(|k| ((lo[k] + hi[k]) / 2.0) as f32).collect();
        let extent = (0..3).map(|k| hi[k] - lo[k]).fold(0.0, f64::max).max(1e-6);
        let mut shapes = Vec::new();
        for sh in &self.shapes {
            let m = &sh.mesh;
            let flat = |v: &[[f32; 3]]| json_floats(&v.iter().flatten().copied().collect::<Vec<f32>>());
            let indices: Vec<String> = m.indices.iter().map(|i| i.to_string()).collect();
            shapes.push(format!(
                "{{\"name\":{},\"shape\":\"{}\",\"color\":{},\"material\":{},\"dimensions\":{},\"positions\":{},\"normals\":{},\"indices\":[{}]}}",
                json_string(sh.info.name),
                sh.info.shape.name(),
                json_string(sh.info.color),
                json_string(sh.info.material),
                json_floats(&sh.dimensions.map(|d| d as f32)),
                flat(&m.positions),
                flat(&m.normals),
                indices.join(",")
            ));
        }
        let poses: Vec<String> = self
            .poses
            .iter()
            .map(|p| format!("[{}]", p.iter().map(|m| json_floats(m)).collect::<Vec<_>>().join(",")))
            .collect();
        let times: Vec<String> = self.times.iter().map(|t| format!("{t}")).collect();
        let views = |list: &[SceneView]| -> String {
            list.iter()
                .map(|v| {
                    let track: Vec<String> = v.poses.iter().map(|m| json_floats(m)).collect();
                    format!(
                        "{{\"name\":{},\"type\":\"{}\",\"color\":{},\"dimensions\":{},\"poses\":[{}]}}",
                        json_string(v.info.name),
                        v.info.shape.name(),
                        json_string(v.info.color),
                        json_floats(&v.dimensions.map(|d| d as f32)),
                        track.join(",")
                    )
                })
                .collect::<Vec<_>>()
                .join(",")
        };
        let data = format!(
            "{{\"name\":{},\"times\":[{}],\"shapes\":[{}],\"poses\":[{}],\"cameras\":[{}],\"lights\":[{}],\"centre\":{},\"extent\":{extent},\"axes_length\":{axes_length}}}",
            json_string(title),
            times.join(","),
            shapes.join(","),
            poses.join(","),
            views(&self.cameras),
            views(&self.lights),
            json_floats(&centre)
        );
        VIEWER
            .replace("<title>rudy scene</title>", &format!("<title>{}</title>", escape_html(title)))
            .replace("/*SCENE_DATA*/null", &data)
    }

    /// Writes [`Scene::html`] to `path`; an error names the path.
    pub fn write_html(&self, path: impl AsRef<Path>, title: &str, axes_length: f64) -> std::io::Result<()> {
        write_file(path.as_ref(), self.html(title, axes_length).as_bytes())
    }

    /// Writes the page to a temporary directory and opens it in the system's
    /// browser (`xdg-open`, `open` or `start`); returns the file's path.
    pub fn open(&self, title: &str) -> std::io::Result<std::path::PathBuf> {
        let dir = std::env::temp_dir().join(format!("rudy-scene-{}", std::process::id()));
        let path = dir.join("scene.html");
        self.write_html(&path, title, 1.0)?;
        let opener = if cfg!(target_os = "macos") {
            ("open", vec![path.display().to_string()])
        } else if cfg!(windows) {
            ("cmd", vec!["/C".into(), "start".into(), path.display().to_string()])
        } else {
            ("xdg-open", vec![path.display().to_string()])
        };
        std::process::Command::new(opener.0).args(&opener.1).spawn()?;
        Ok(path)
    }

    /// Serves the page on 127.0.0.1 at `port` (the next free port when it is
    /// taken, as PyDy's server does) until the process is interrupted;
    /// `on_ready` gets the address once it listens.
    pub fn serve(&self, port: u16, title: &str, on_ready: impl FnOnce(std::net::SocketAddr)) -> std::io::Result<()> {
        use std::io::{Read, Write};
        let listener =
            (0..100).find_map(|k| std::net::TcpListener::bind(("127.0.0.1", port.saturating_add(k))).ok()).ok_or_else(
                || std::io::Error::other(format!("no free port from {port} to {}", port.saturating_add(99))),
            )?;
        on_ready(listener.local_addr()?);
        let page = self.html(title, 1.0);
        for stream in listener.incoming() {
            let mut stream = stream?;
            let mut request = [0u8; 1024];
            let _ = stream.read(&mut request);
            let head = format!(
                "HTTP/1.1 200 OK\r\nContent-Type: text/html; charset=utf-8\r\nContent-Length: {}\r\nConnection: close\r\n\r\n",
                page.len()
            );
            let _ = stream.write_all(head.as_bytes()).and_then(|_| stream.write_all(page.as_bytes()));
        }
        Ok(())
    }

    /// Writes [`Scene::glb`] to `path`; an error names the path.
    pub fn write_glb(&self, path: impl AsRef<Path>) -> std::io::Result<()> {
        write_file(path.as_ref(), &self.glb())
    }
}

/// Writes `bytes` to `path`, making its folder; an error names the path.
fn write_file(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| at(dir, e))?;
    }
    std::fs::write(path, bytes).map_err(|e| at(path, e))
}

/// The viewer: HTML, CSS and this crate's own WebGL2 code.
const VIEWER: &str = include_str!("viewer.html");

fn escape_html(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

const IDENTITY: [f32; 16] = [1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0];

/// Translation and rotation (a unit quaternion `[x, y, z, w]`) of a pose.
pub fn pose_trs(pose: [f32; 16]) -> ([f32; 3], [f32; 4]) {
    let m = glam::Mat4::from_cols_array(&pose);
    let rotation = glam::Quat::from_mat3(&glam::Mat3::from_mat4(m)).normalize();
    (m.w_axis.truncate().to_array(), rotation.to_array())
}

fn f32_bytes<'a>(values: impl Iterator<Item = &'a f32>) -> Vec<u8> {
    values.flat_map(|v| v.to_le_bytes()).collect()
}

fn u32_bytes(values: &[u32]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

fn json_floats(v: &[f32]) -> String {
    let parts: Vec<String> = v.iter().map(|x| if x.is_finite() { format!("{x}") } else { "0".into() }).collect();
    format!("[{}]", parts.join(","))
}

fn json_string(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '<' => out.push_str("\\u003c"),
            c if (c as u32) < 0x20 => {
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// A CSS color keyword or `#rrggbb` as linear RGB (glTF's base color);
/// anything else is grey.
pub fn linear_rgb(color: &str) -> [f32; 3] {
    let srgb = css_color(color).unwrap_or([128, 128, 128]);
    srgb.map(|c| {
        let c = c as f32 / 255.0;
        if c <= 0.04045 {
            c / 12.92
        } else {
            ((c + 0.055) / 1.055).powf(2.4)
        }
    })
}

fn css_color(color: &str) -> Option<[u8; 3]> {
    let c = color.trim().to_ascii_lowercase();
    if let Some(hex) = c.strip_prefix('#') {
        if hex.len() == 6 {
            let v = u32::from_str_radix(hex, 16).ok()?;
            return Some([(v >> 16) as u8, (v >> 8) as u8, v as u8]);
        }
        return None;
    }
    CSS_COLORS.binary_search_by(|(name, _)| name.cmp(&c.as_str())).ok().map(|i| CSS_COLORS[i].1)
}

/// The 148 CSS color keywords (three.js takes the same), sorted by name;
/// generated from matplotlib's `CSS4_COLORS`.
const CSS_COLORS: [(&str, [u8; 3]); 148] = [
    ("aliceblue", [240, 248, 255]),
    ("antiquewhite", [250, 235, 215]),
    ("aqua", [0, 255, 255]),
    ("aquamarine", [127, 255, 212]),
    ("azure", [240, 255, 255]),
    ("beige", [245, 245, 220]),
    ("bisque", [255, 228, 196]),
    ("black", [0, 0, 0]),
    ("blanchedalmond", [255, 235, 205]),
    ("blue", [0, 0, 255]),
    ("blueviolet", [138, 43, 226]),
    ("brown", [165, 42, 42]),
    ("burlywood", [222, 184, 135]),
    ("cadetblue", [95, 158, 160]),
    ("chartreuse", [127, 255, 0]),
    ("chocolate", [210, 105, 30]),
    ("coral", [255, 127, 80]),
    ("cornflowerblue", [100, 149, 237]),
    ("cornsilk", [255, 248, 220]),
    ("crimson", [220, 20, 60]),
    ("cyan", [0, 255, 255]),
    ("darkblue", [0, 0, 139]),
    ("darkcyan", [0, 139, 139]),
    ("darkgoldenrod", [184, 134, 11]),
    ("darkgray", [169, 169, 169]),
    ("darkgreen", [0, 100, 0]),
    ("darkgrey", [169, 169, 169]),
    ("darkkhaki", [189, 183, 107]),
    ("darkmagenta", [139, 0, 139]),
    ("darkolivegreen", [85, 107, 47]),
    ("darkorange", [255, 140, 0]),
    ("darkorchid", [153, 50, 204]),
    ("darkred", [139, 0, 0]),
    ("darksalmon", [233, 150, 122]),
    ("darkseagreen", [143, 188, 143]),
    ("darkslateblue", [72, 61, 139]),
    ("darkslategray", [47, 79, 79]),
    ("darkslategrey", [47, 79, 79]),
    ("darkturquoise", [0, 206, 209]),
    ("darkviolet", [148, 0, 211]),
    ("deeppink", [255, 20, 147]),
    ("deepskyblue", [0, 191, 255]),
    ("dimgray", [105, 105, 105]),
    ("dimgrey", [105, 105, 105]),
    ("dodgerblue", [30, 144, 255]),
    ("firebrick", [178, 34, 34]),
    ("floralwhite", [255, 250, 240]),
    ("forestgreen", [34, 139, 34]),
    ("fuchsia", [255, 0, 255]),
    ("gainsboro", [220, 220, 220]),
    ("ghostwhite", [248, 248, 255]),
    ("gold", [255, 215, 0]),
    ("goldenrod", [218, 165, 32]),
    ("gray", [128, 128, 128]),
    ("green", [0, 128, 0]),
    ("greenyellow", [173, 255, 47]),
    ("grey", [128, 128, 128]),
    ("honeydew", [240, 255, 240]),
    ("hotpink", [255, 105, 180]),
    ("indianred", [205, 92, 92]),
    ("indigo", [75, 0, 130]),
    ("ivory", [255, 255, 240]),
    ("khaki", [240, 230, 140]),
    ("lavender", [230, 230, 250]),
    ("lavenderblush", [255, 240, 245]),
    ("lawngreen", [124, 252, 0]),
    ("lemonchiffon", [255, 250, 205]),
    ("lightblue", [173, 216, 230]),
    ("lightcoral", [240, 128, 128]),
    ("lightcyan", [224, 255, 255]),
    ("lightgoldenrodyellow", [250, 250, 210]),
    ("lightgray", [211, 211, 211]),
    ("lightgreen", [144, 238, 144]),
    ("lightgrey", [211, 211, 211]),
    ("lightpink", [255, 182, 193]),
    ("lightsalmon", [255, 160, 122]),
    ("lightseagreen", [32, 178, 170]),
    ("lightskyblue", [135, 206, 250]),
    ("lightslategray", [119, 136, 153]),
    ("lightslategrey", [119, 136, 153]),
    ("lightsteelblue", [176, 196, 222]),
    ("lightyellow", [255, 255, 224]),
    ("lime", [0, 255, 0]),
    ("limegreen", [50, 205, 50]),
    ("linen", [250, 240, 230]),
    ("magenta", [255, 0, 255]),
    ("maroon", [128, 0, 0]),
    ("mediumaquamarine", [102, 205, 170]),
    ("mediumblue", [0, 0, 205]),
    ("mediumorchid", [186, 85, 211]),
    ("mediumpurple", [147, 112, 219]),
    ("mediumseagreen", [60, 179, 113]),
    ("mediumslateblue", [123, 104, 238]),
    ("mediumspringgreen", [0, 250, 154]),
    ("mediumturquoise", [72, 209, 204]),
    ("mediumvioletred", [199, 21, 133]),
    ("midnightblue", [25, 25, 112]),
    ("mintcream", [245, 255, 250]),
    ("mistyrose", [255, 228, 225]),
    ("moccasin", [255, 228, 181]),
    ("navajowhite", [255, 222, 173]),
    ("navy", [0, 0, 128]),
    ("oldlace", [253, 245, 230]),
    ("olive", [128, 128, 0]),
    ("olivedrab", [107, 142, 35]),
    ("orange", [255, 165, 0]),
    ("orangered", [255, 69, 0]),
    ("orchid", [218, 112, 214]),
    ("palegoldenrod", [238, 232, 170]),
    ("palegreen", [152, 251, 152]),
    ("paleturquoise", [175, 238, 238]),
    ("palevioletred", [219, 112, 147]),
    ("papayawhip", [255, 239, 213]),
    ("peachpuff", [255, 218, 185]),
    ("peru", [205, 133, 63]),
    ("pink", [255, 192, 203]),
    ("plum", [221, 160, 221]),
    ("powderblue", [176, 224, 230]),
    ("purple", [128, 0, 128]),
    ("rebeccapurple", [102, 51, 153]),
    ("red", [255, 0, 0]),
    ("rosybrown", [188, 143, 143]),
    ("royalblue", [65, 105, 225]),
    ("saddlebrown", [139, 69, 19]),
    ("salmon", [250, 128, 114]),
    ("sandybrown", [244, 164, 96]),
    ("seagreen", [46, 139, 87]),
    ("seashell", [255, 245, 238]),
    ("sienna", [160, 82, 45]),
    ("silver", [192, 192, 192]),
    ("skyblue", [135, 206, 235]),
    ("slateblue", [106, 90, 205]),
    ("slategray", [112, 128, 144]),
    ("slategrey", [112, 128, 144]),
    ("snow", [255, 250, 250]),
    ("springgreen", [0, 255, 127]),
    ("steelblue", [70, 130, 180]),
    ("tan", [210, 180, 140]),
    ("teal", [0, 128, 128]),
    ("thistle", [216, 191, 216]),
    ("tomato", [255, 99, 71]),
    ("turquoise", [64, 224, 208]),
    ("violet", [238, 130, 238]),
    ("wheat", [245, 222, 179]),
    ("white", [255, 255, 255]),
    ("whitesmoke", [245, 245, 245]),
    ("yellow", [255, 255, 0]),
    ("yellowgreen", [154, 205, 50]),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn css_colors_and_poses() {
        assert_eq!(css_color("Red"), Some([255, 0, 0]));
        assert_eq!(css_color("#336699"), Some([0x33, 0x66, 0x99]));
        assert_eq!(css_color("no-such-color"), None);
        assert_eq!(css_color("RebeccaPurple"), Some([102, 51, 153]));
        assert!(CSS_COLORS.windows(2).all(|w| w[0].0 < w[1].0), "sorted for the binary search");
        // sRGB 128 is linear 0.2158605.
        assert!((linear_rgb("grey")[0] - 0.215_860_5).abs() < 1e-6);
        // A quarter turn about z: quaternion (0, 0, sin 45, cos 45).
        let pose = [0.0, 1.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 2.0, 3.0, 1.0];
        let (t, r) = pose_trs(pose);
        let h = std::f32::consts::FRAC_1_SQRT_2;
        assert_eq!(t, [1.0, 2.0, 3.0]);
        assert!((r[2] - h).abs() < 1e-6 && (r[3] - h).abs() < 1e-6 && r[0].abs() < 1e-6 && r[1].abs() < 1e-6);
    }
}
