//! The robot a series moves: the planar model of the URDF (root joints
//! `base_x`, `base_z`, `base_pitch`, the joints a series does not carry
//! locked) and the URDF's link tree, so that every sample gives the world
//! pose of every link by the `dynamics` crate's forward kinematics, the
//! same kinematics the planner used.  Plots draw stick figures from these
//! poses and logs publish them on `/tf`.

use std::collections::HashMap;

use dynamics::{Data, Model, RootJoint, build_model, forward_kinematics, frame_placement};
use nalgebra::{Isometry3, Rotation3, Translation3, UnitQuaternion};

use crate::error::RobotError;
use crate::series::GaitSeries;

/// Forward kinematics' reusable storage (see [`Robot::workspace`]).
pub type Workspace = Data<f64>;

/// A URDF link and its parent link (`None`: the root, carried by the
/// planar base).
#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    pub name: String,
    pub parent: Option<usize>,
    /// The centre of the link's first visual, in the link's frame: a
    /// stick figure draws the root (a trunk with no child link above
    /// it) up to twice this.
    pub visual_centre: Option<[f64; 3]>,
    frame: usize,
}

#[derive(Debug, Clone)]
pub struct Robot {
    model: Model,
    /// Parents before children.
    links: Vec<Link>,
    /// For each configuration coordinate, the series column it comes from.
    q_columns: Vec<String>,
}

impl Robot {
    /// The planar model of `urdf` with `locks` (joint, value) frozen, as
    /// the planner builds it (hip roll and yaw locked at 0).
    pub fn planar(urdf: &str, locks: &[(String, f64)]) -> Result<Self, RobotError> {
        let model = build_model(urdf, RootJoint::Planar, locks)?;
        let robot = urdf_rs::read_from_string(urdf).map_err(|e| RobotError::Urdf(e.to_string()))?;
        let links = link_tree(&robot, &model)?;
        let mut q_columns = vec![String::new(); model.nq];
        for j in &model.joints {
            // Planar root joints are single coordinates named as the
            // base columns; every other joint is `J_q`.
            q_columns[j.idx_q] = match j.name.as_str() {
                "base_x" | "base_z" | "base_pitch" => j.name.clone(),
                n => format!("{n}_q"),
            };
        }
        Ok(Self {
            model,
            links,
            q_columns,
        })
    }

    /// The planar model for a series: every movable URDF joint without a
    /// `J_q` column is locked at 0 (the planner's trajectories carry only
    /// the sagittal joints; hip roll and yaw stay at 0).
    pub fn planar_for(urdf: &str, series: &GaitSeries) -> Result<Self, RobotError> {
        let robot = urdf_rs::read_from_string(urdf).map_err(|e| RobotError::Urdf(e.to_string()))?;
        use urdf_rs::JointType as T;
        let locks: Vec<(String, f64)> = robot
            .joints
            .iter()
            .filter(|j| matches!(j.joint_type, T::Revolute | T::Continuous | T::Prismatic))
            .filter(|j| series.column(&format!("{}_q", j.name)).is_none())
            .map(|j| (j.name.clone(), 0.0))
            .collect();
        let r = Self::planar(urdf, &locks)?;
        r.check(series)?;
        Ok(r)
    }

    pub fn urdf(&self) -> &str {
        &self.model.urdf
    }

    pub fn model(&self) -> &Model {
        &self.model
    }

    pub fn links(&self) -> &[Link] {
        &self.links
    }

    /// The series column of each configuration coordinate, in `q` order.
    pub fn q_columns(&self) -> &[String] {
        &self.q_columns
    }

    pub fn link_index(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l.name == name)
    }

    /// Fails, naming the column, unless the series has every column the
    /// configuration needs.
    pub fn check(&self, series: &GaitSeries) -> Result<(), RobotError> {
        for (j, c) in self.model.joints.iter().zip(self.joint_columns()) {
            if series.column(c).is_none() {
                return Err(RobotError::MissingColumn {
                    column: c.to_string(),
                    coordinate: j.name.clone(),
                });
            }
        }
        Ok(())
    }

    fn joint_columns(&self) -> impl Iterator<Item = &str> {
        self.model
            .joints
            .iter()
            .map(|j| self.q_columns[j.idx_q].as_str())
    }

    /// The configuration at row `row`, the base moved forward by
    /// `x_offset` (a later cycle of a periodic plan).
    pub fn configuration(
        &self,
        series: &GaitSeries,
        row: usize,
        x_offset: f64,
    ) -> Result<Vec<f64>, RobotError> {
        self.q_columns
            .iter()
            .map(|c| {
                let v = series
                    .column(c)
                    .and_then(|col| col.get(row))
                    .ok_or_else(|| RobotError::MissingColumn {
                        column: c.clone(),
                        coordinate: c.trim_end_matches("_q").to_string(),
                    })?;
                Ok(if c == "base_x" { v + x_offset } else { *v })
            })
            .collect()
    }

    /// A workspace for [`Robot::link_poses`], reused across samples.
    pub fn workspace(&self) -> Data<f64> {
        Data::new(&self.model)
    }

    /// The world pose of every link (in [`Robot::links`] order) at
    /// configuration `q`.
    pub fn link_poses(
        &self,
        data: &mut Data<f64>,
        q: &[f64],
    ) -> Result<Vec<Isometry3<f64>>, RobotError> {
        forward_kinematics(&self.model, data, q)?;
        self.links
            .iter()
            .map(|l| {
                let m = frame_placement(&self.model, data, l.frame)?;
                let r = Rotation3::from_matrix_unchecked(m.rotation);
                Ok(Isometry3::from_parts(
                    Translation3::from(m.translation),
                    UnitQuaternion::from_rotation_matrix(&r),
                ))
            })
            .collect()
    }

    /// Link poses at row `row` of a series (see [`Robot::configuration`]).
    pub fn poses_at(
        &self,
        data: &mut Data<f64>,
        series: &GaitSeries,
        row: usize,
        x_offset: f64,
    ) -> Result<Vec<Isometry3<f64>>, RobotError> {
        let q = self.configuration(series, row, x_offset)?;
        self.link_poses(data, &q)
    }
}

/// The URDF's links, parents first, each with its model frame.
fn link_tree(robot: &urdf_rs::Robot, model: &Model) -> Result<Vec<Link>, RobotError> {
    let parent_of: HashMap<&str, &str> = robot
        .joints
        .iter()
        .map(|j| (j.child.link.as_str(), j.parent.link.as_str()))
        .collect();
    let mut links: Vec<Link> = Vec::with_capacity(robot.links.len());
    let mut index: HashMap<&str, usize> = HashMap::new();
    // The model validated the tree (one root, no loops), so repeated
    // passes place every link after its parent.
    while links.len() < robot.links.len() {
        let before = links.len();
        for l in &robot.links {
            let name = l.name.as_str();
            if index.contains_key(name) {
                continue;
            }
            let parent = match parent_of.get(name) {
                None => None,
                Some(p) => match index.get(p) {
                    Some(&i) => Some(i),
                    None => continue,
                },
            };
            index.insert(name, links.len());
            links.push(Link {
                name: l.name.clone(),
                parent,
                visual_centre: l.visual.first().map(|v| v.origin.xyz.0),
                frame: model.frame_id(name)?,
            });
        }
        if links.len() == before {
            return Err(RobotError::Urdf("the links do not form a tree".into()));
        }
    }
    Ok(links)
}
