//! The car's kinematic tree, read from URDF and checked: links with mass properties, joints with
//! their frames, and the visual geometry viewers can draw.
//!
//! URDF fields used: `link/inertial` (origin, mass, inertia), `link/visual` (origin, box,
//! cylinder, sphere, mesh filename, material colour), `joint` (type prismatic, revolute,
//! continuous or fixed; origin; parent; child; axis; limit lower/upper). Ignored: collision
//! geometry (tires are our own contact model), joint dynamics/friction/mimic/safety
//! controllers, effort and velocity limits, transmissions and gazebo tags.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use rapier3d_f64::glamx::{DMat3, DQuat, DVec3, EulerRot};

use crate::error::SimError;

/// A rigid transform: rotation then translation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transform {
    /// Translation [m].
    pub translation: DVec3,
    /// Rotation.
    pub rotation: DQuat,
}

impl Transform {
    /// The identity.
    pub const IDENTITY: Transform = Transform {
        translation: DVec3::ZERO,
        rotation: DQuat::IDENTITY,
    };

    /// From a URDF origin: xyz, and rpy as fixed-axis roll-pitch-yaw (R = Rz(y)·Ry(p)·Rx(r)).
    pub fn from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Self {
        Self {
            translation: DVec3::from_array(xyz),
            rotation: DQuat::from_euler(EulerRot::ZYX, rpy[2], rpy[1], rpy[0]),
        }
    }

    /// A pure translation.
    pub fn from_translation(translation: DVec3) -> Self {
        Self {
            translation,
            rotation: DQuat::IDENTITY,
        }
    }

    /// `self ∘ other`: first `other`, then `self`.
    pub fn then(&self, other: &Transform) -> Transform {
        Transform {
            translation: self.translation + self.rotation * other.translation,
            rotation: (self.rotation * other.rotation).normalize(),
        }
    }

    /// The inverse transform.
    pub fn inverse(&self) -> Transform {
        let inv = self.rotation.conjugate();
        Transform {
            translation: -(inv * self.translation),
            rotation: inv,
        }
    }

    /// Applies the transform to a point.
    pub fn transform_point(&self, p: DVec3) -> DVec3 {
        self.translation + self.rotation * p
    }
}

/// Visual geometry, in the link frame.
#[derive(Debug, Clone, PartialEq)]
pub enum Geometry {
    /// A box with full side lengths [m].
    Box {
        /// x, y, z lengths.
        size_m: [f64; 3],
    },
    /// A cylinder along the local z axis.
    Cylinder {
        /// Radius [m].
        radius_m: f64,
        /// Length [m].
        length_m: f64,
    },
    /// A sphere.
    Sphere {
        /// Radius [m].
        radius_m: f64,
    },
    /// A mesh file, as named in the URDF.
    Mesh {
        /// The file name.
        filename: String,
        /// Scale per axis.
        scale: [f64; 3],
    },
}

/// One visual element of a link.
#[derive(Debug, Clone, PartialEq)]
pub struct Visual {
    /// Its pose in the link frame.
    pub link_from_visual: Transform,
    /// Its shape.
    pub geometry: Geometry,
    /// RGBA colour in [0, 1], if the URDF gives one.
    pub rgba: Option<[f64; 4]>,
}

/// A link: a rigid body of the car.
#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    /// Its URDF name.
    pub name: String,
    /// Mass [kg], > 0.
    pub mass_kg: f64,
    /// Centre of mass in the link frame [m].
    pub com_in_link: DVec3,
    /// Inertia tensor about the centre of mass, in link axes [kg m²].
    pub inertia_in_link: DMat3,
    /// What viewers draw.
    pub visuals: Vec<Visual>,
}

/// The motion a joint allows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JointKind {
    /// Translation along the axis, between limits [m].
    Prismatic {
        /// Lower limit [m].
        lower: f64,
        /// Upper limit [m].
        upper: f64,
    },
    /// Rotation about the axis, between limits [rad].
    Revolute {
        /// Lower limit [rad].
        lower: f64,
        /// Upper limit [rad].
        upper: f64,
    },
    /// Unlimited rotation about the axis.
    Continuous,
    /// No motion.
    Fixed,
}

/// A joint between a parent and a child link.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Its URDF name.
    pub name: String,
    /// The motion it allows.
    pub kind: JointKind,
    /// Index of the parent link.
    pub parent: usize,
    /// Index of the child link.
    pub child: usize,
    /// The joint frame (= the child link frame at zero coordinate) in the parent link frame.
    pub parent_from_joint: Transform,
    /// Unit axis in the joint frame.
    pub axis: DVec3,
}

/// The checked tree: links, and joints ordered parents first (so building in order always
/// inserts a child after its parent).
#[derive(Debug, Clone, PartialEq)]
pub struct Articulation {
    /// The URDF file it came from.
    pub path: PathBuf,
    /// The robot name.
    pub name: String,
    /// All links.
    pub links: Vec<Link>,
    /// All joints, parents before children.
    pub joints: Vec<Joint>,
    /// Index of the root link.
    pub root: usize,
}

impl Articulation {
    /// Reads and checks the URDF at `path`.
    pub fn load(path: &Path) -> Result<Self, SimError> {
        let text = std::fs::read_to_string(path).map_err(|e| SimError::Urdf {
            path: path.to_owned(),
            message: format!("cannot read the file: {e}"),
        })?;
        Self::parse(path, &text)
    }

    /// Checks a URDF given as text; `path` is only used in messages.
    pub fn parse(path: &Path, text: &str) -> Result<Self, SimError> {
        let err = |message: String| SimError::Urdf {
            path: path.to_owned(),
            message,
        };
        let robot =
            urdf_rs::read_from_string(text).map_err(|e| err(format!("not a valid URDF: {e}")))?;
        let materials: BTreeMap<String, [f64; 4]> = robot
            .materials
            .iter()
            .filter_map(|m| m.color.as_ref().map(|c| (m.name.clone(), c.rgba.0)))
            .collect();

        let mut index: BTreeMap<&str, usize> = BTreeMap::new();
        let mut links = Vec::with_capacity(robot.links.len());
        for (i, l) in robot.links.iter().enumerate() {
            if index.insert(l.name.as_str(), i).is_some() {
                return Err(err(format!("link `{}` is defined twice", l.name)));
            }
            links.push(link(l, &materials).map_err(err)?);
        }

        let mut parent_of: BTreeMap<usize, usize> = BTreeMap::new();
        let mut joints = Vec::with_capacity(robot.joints.len());
        let mut joint_names = BTreeMap::new();
        for j in &robot.joints {
            if joint_names.insert(j.name.as_str(), ()).is_some() {
                return Err(err(format!("joint `{}` is defined twice", j.name)));
            }
            let find = |name: &str, role: &str| {
                index.get(name).copied().ok_or_else(|| {
                    err(format!(
                        "joint `{}` names {role} link `{name}`, which the URDF does not define",
                        j.name
                    ))
                })
            };
            let parent = find(&j.parent.link, "parent")?;
            let child = find(&j.child.link, "child")?;
            if parent_of.insert(child, parent).is_some() {
                return Err(err(format!(
                    "link `{}` is the child of more than one joint: a car is a tree",
                    j.child.link
                )));
            }
            let axis = DVec3::from_array(j.axis.xyz.0);
            let kind = match j.joint_type {
                urdf_rs::JointType::Prismatic => JointKind::Prismatic {
                    lower: j.limit.lower,
                    upper: j.limit.upper,
                },
                urdf_rs::JointType::Revolute => JointKind::Revolute {
                    lower: j.limit.lower,
                    upper: j.limit.upper,
                },
                urdf_rs::JointType::Continuous => JointKind::Continuous,
                urdf_rs::JointType::Fixed => JointKind::Fixed,
                ref other => {
                    return Err(err(format!(
                        "joint `{}` has type {other:?}; only prismatic, revolute, continuous and fixed joints are supported",
                        j.name
                    )));
                }
            };
            if let JointKind::Prismatic { lower, upper } | JointKind::Revolute { lower, upper } =
                kind
                && !(lower.is_finite() && upper.is_finite() && lower < upper)
            {
                return Err(err(format!(
                    "joint `{}` needs a <limit> with finite lower < upper (got {lower} .. {upper})",
                    j.name
                )));
            }
            let moving = !matches!(kind, JointKind::Fixed);
            if moving && !(axis.is_finite() && axis.length() > 1e-9) {
                return Err(err(format!(
                    "joint `{}` has a zero or non-finite axis",
                    j.name
                )));
            }
            let origin = &j.origin;
            let parent_from_joint = Transform::from_xyz_rpy(origin.xyz.0, origin.rpy.0);
            if !(parent_from_joint.translation.is_finite()
                && parent_from_joint.rotation.is_finite())
            {
                return Err(err(format!("joint `{}` has a non-finite origin", j.name)));
            }
            joints.push(Joint {
                name: j.name.clone(),
                kind,
                parent,
                child,
                parent_from_joint,
                axis: axis.normalize_or_zero(),
            });
        }

        let roots: Vec<usize> = (0..links.len())
            .filter(|i| !parent_of.contains_key(i))
            .collect();
        let root = match roots.as_slice() {
            [r] => *r,
            [] => return Err(err("every link has a parent: the joints form a loop".into())),
            many => {
                let names: Vec<&str> = many.iter().map(|&i| links[i].name.as_str()).collect();
                return Err(err(format!(
                    "the URDF has {} separate trees (roots {names:?}); the car must be one tree",
                    many.len()
                )));
            }
        };
        // Parents first: order joints by the depth of their child.
        let depth = |mut link: usize| {
            let mut d = 0;
            while let Some(&p) = parent_of.get(&link) {
                link = p;
                d += 1;
                if d > links.len() {
                    return usize::MAX;
                }
            }
            d
        };
        if joints.iter().any(|j| depth(j.child) == usize::MAX) {
            return Err(err("the joints form a loop".into()));
        }
        joints.sort_by_key(|j| depth(j.child));
        Ok(Self {
            path: path.to_owned(),
            name: robot.name.clone(),
            links,
            joints,
            root,
        })
    }

    /// The index of the link called `name`.
    pub fn link_index(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l.name == name)
    }

    /// The index of the joint called `name`.
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// The joint whose child is `link`, if any.
    pub fn parent_joint(&self, link: usize) -> Option<usize> {
        self.joints.iter().position(|j| j.child == link)
    }

    /// The pose of every link frame relative to the root link frame with all joint coordinates
    /// at zero.
    pub fn rest_poses_in_root(&self) -> Vec<Transform> {
        let mut poses = vec![Transform::IDENTITY; self.links.len()];
        for j in &self.joints {
            poses[j.child] = poses[j.parent].then(&j.parent_from_joint);
        }
        poses
    }

    /// The links below `link` (itself included).
    pub fn subtree(&self, link: usize) -> Vec<usize> {
        let mut out = vec![link];
        let mut i = 0;
        while i < out.len() {
            let l = out[i];
            out.extend(
                self.joints
                    .iter()
                    .filter(|j| j.parent == l)
                    .map(|j| j.child),
            );
            i += 1;
        }
        out
    }
}

fn link(l: &urdf_rs::Link, materials: &BTreeMap<String, [f64; 4]>) -> Result<Link, String> {
    let inertial = &l.inertial;
    let mass_kg = inertial.mass.value;
    if !(mass_kg.is_finite() && mass_kg > 0.0) {
        return Err(format!(
            "link `{}` has mass {mass_kg}: every link needs an <inertial> with a mass > 0",
            l.name
        ));
    }
    let i = &inertial.inertia;
    let tensor = DMat3::from_cols_array(&[
        i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
    ]);
    let link_from_inertial = Transform::from_xyz_rpy(inertial.origin.xyz.0, inertial.origin.rpy.0);
    let r = DMat3::from_quat(link_from_inertial.rotation);
    let inertia_in_link = r * tensor * r.transpose();
    let principal = [i.ixx, i.iyy, i.izz];
    let positive_definite = principal.iter().all(|v| v.is_finite() && *v > 0.0)
        && tensor.determinant() > 0.0
        && i.ixx + i.iyy >= i.izz * (1.0 - 1e-9)
        && i.iyy + i.izz >= i.ixx * (1.0 - 1e-9)
        && i.izz + i.ixx >= i.iyy * (1.0 - 1e-9);
    if !positive_definite {
        return Err(format!(
            "link `{}` has an inertia tensor that is not physical (it must be positive definite and \
             satisfy the triangle inequality): ixx={} iyy={} izz={}",
            l.name, i.ixx, i.iyy, i.izz
        ));
    }
    let visuals = l
        .visual
        .iter()
        .map(|v| Visual {
            link_from_visual: Transform::from_xyz_rpy(v.origin.xyz.0, v.origin.rpy.0),
            geometry: match &v.geometry {
                urdf_rs::Geometry::Box { size } => Geometry::Box { size_m: size.0 },
                urdf_rs::Geometry::Cylinder { radius, length } => Geometry::Cylinder {
                    radius_m: *radius,
                    length_m: *length,
                },
                urdf_rs::Geometry::Capsule { radius, length } => Geometry::Cylinder {
                    radius_m: *radius,
                    length_m: *length,
                },
                urdf_rs::Geometry::Sphere { radius } => Geometry::Sphere { radius_m: *radius },
                urdf_rs::Geometry::Mesh { filename, scale } => Geometry::Mesh {
                    filename: filename.clone(),
                    scale: scale.map(|s| s.0).unwrap_or([1.0; 3]),
                },
            },
            rgba: v.material.as_ref().and_then(|m| {
                m.color
                    .as_ref()
                    .map(|c| c.rgba.0)
                    .or_else(|| materials.get(&m.name).copied())
            }),
        })
        .collect();
    Ok(Link {
        name: l.name.clone(),
        mass_kg,
        com_in_link: link_from_inertial.translation,
        inertia_in_link,
        visuals,
    })
}
