//! What `cargo metadata` says about the workspace: where it and its target
//! directory are, which packages have a `vcan` test target, and which
//! binaries those tests may spawn.
use crate::cmd;
use anyhow::{Context, Result};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The integration-test target that holds a package's tests needing a
/// real SocketCAN bus (`tests/vcan.rs`).
pub const VCAN_TARGET: &str = "vcan";

/// A workspace member.
#[derive(Debug, Clone, PartialEq)]
pub struct Package {
    /// Cargo's package id, as in the `package_id` of build messages.
    pub id: String,
    pub name: String,
    /// The directory of its Cargo.toml; tests run with this as their
    /// working directory, as under `cargo test`.
    pub dir: PathBuf,
    /// Names of its binary targets.
    pub bins: Vec<String>,
    /// Its path dependencies (normal and dev).
    pub path_deps: Vec<PathDep>,
}

/// A dependency on another package of the workspace.
#[derive(Debug, Clone, PartialEq)]
pub struct PathDep {
    /// The directory of its Cargo.toml.
    pub dir: PathBuf,
    /// The features asked of it (e.g. `canbus = { features = ["physics"] }`).
    pub features: Vec<String>,
}

#[derive(Debug)]
pub struct Workspace {
    pub root: PathBuf,
    /// Cargo's target directory (CARGO_TARGET_DIR or the configured one).
    pub target_dir: PathBuf,
    pub members: Vec<Package>,
    /// Packages that have a `vcan` test target.
    pub vcan_packages: Vec<Package>,
}

impl Workspace {
    /// Reads `cargo metadata` of the workspace around the current directory.
    pub fn load(cargo: &str) -> Result<Self> {
        let json = cmd::stdout(Command::new(cargo).args([
            "metadata",
            "--format-version",
            "1",
            "--no-deps",
        ]))?;
        parse(&json)
    }

    /// Where the VM's kernel, modules, busybox and initramfs are kept.
    pub fn vm_cache(&self) -> PathBuf {
        self.target_dir.join("vcan-vm")
    }

    /// Packages whose binaries the vcan tests may spawn: the vcan packages
    /// and their direct workspace dependencies, those of them that have
    /// binaries.
    pub fn bin_packages(&self) -> Vec<&Package> {
        let wanted = |m: &Package| {
            self.vcan_packages
                .iter()
                .any(|v| v.id == m.id || v.path_deps.iter().any(|d| d.dir == m.dir))
        };
        self.members
            .iter()
            .filter(|m| !m.bins.is_empty() && wanted(m))
            .collect()
    }

    /// The features the vcan packages ask of the packages in
    /// [`bin_packages`](Self::bin_packages), as `package/feature`: their
    /// binaries must be built with them, as `cargo test` of the vcan
    /// packages alone would not build them (sim's vcan test spawns the
    /// `mit-sim` of `canbus` with `physics`).
    pub fn bin_features(&self) -> Vec<String> {
        let mut features = Vec::new();
        for m in self.bin_packages() {
            let deps = self.vcan_packages.iter().flat_map(|v| &v.path_deps);
            for f in deps.filter(|d| d.dir == m.dir).flat_map(|d| &d.features) {
                let f = format!("{}/{f}", m.name);
                if !features.contains(&f) {
                    features.push(f);
                }
            }
        }
        features
    }

    /// Keeps only the vcan packages named in `names` (all if it is empty).
    pub fn select(&mut self, names: &[String]) -> Result<()> {
        for name in names {
            if !self.vcan_packages.iter().any(|p| &p.name == name) {
                anyhow::bail!("package {name} has no `{VCAN_TARGET}` test target");
            }
        }
        if !names.is_empty() {
            self.vcan_packages.retain(|p| names.contains(&p.name));
        }
        Ok(())
    }
}

/// Parses the output of `cargo metadata --format-version 1 --no-deps`.
fn parse(json: &str) -> Result<Workspace> {
    let meta: Value = serde_json::from_str(json).context("cargo metadata: not JSON")?;
    let path = |key: &str| -> Result<PathBuf> {
        meta[key]
            .as_str()
            .map(PathBuf::from)
            .with_context(|| format!("cargo metadata: no {key}"))
    };
    let (root, target_dir) = (path("workspace_root")?, path("target_directory")?);

    let packages = meta["packages"]
        .as_array()
        .context("cargo metadata: no packages")?;
    let members: Vec<Package> = packages.iter().map(package).collect::<Result<_>>()?;
    let vcan_packages = members
        .iter()
        .zip(packages)
        .filter(|(_, raw)| has_test_target(raw, VCAN_TARGET))
        .map(|(p, _)| p.clone())
        .collect();
    Ok(Workspace {
        root,
        target_dir,
        members,
        vcan_packages,
    })
}

fn package(raw: &Value) -> Result<Package> {
    let field = |key: &str| {
        raw[key]
            .as_str()
            .with_context(|| format!("cargo metadata: package without {key}"))
    };
    let manifest = Path::new(field("manifest_path")?);
    let targets = raw["targets"].as_array().into_iter().flatten();
    let bins = targets
        .filter(|t| has_kind(t, "bin"))
        .filter_map(|t| t["name"].as_str().map(String::from))
        .collect();
    let deps = raw["dependencies"].as_array().into_iter().flatten();
    let path_deps = deps
        .filter(|d| d["kind"].is_null() || d["kind"] == "dev")
        .filter_map(|d| {
            let features = d["features"].as_array().into_iter().flatten();
            Some(PathDep {
                dir: PathBuf::from(d["path"].as_str()?),
                features: features
                    .filter_map(|f| f.as_str().map(String::from))
                    .collect(),
            })
        })
        .collect();
    Ok(Package {
        id: field("id")?.to_string(),
        name: field("name")?.to_string(),
        dir: manifest.parent().unwrap_or(Path::new("/")).to_path_buf(),
        bins,
        path_deps,
    })
}

fn has_test_target(raw: &Value, name: &str) -> bool {
    let mut targets = raw["targets"].as_array().into_iter().flatten();
    targets.any(|t| t["name"] == name && has_kind(t, "test"))
}

/// Whether a target (of `cargo metadata` or of a build message) has `kind`.
pub fn has_kind(target: &Value, kind: &str) -> bool {
    target["kind"]
        .as_array()
        .is_some_and(|kinds| kinds.iter().any(|k| k == kind))
}

#[cfg(test)]
mod tests {
    use super::*;

    const META: &str = r#"{
      "workspace_root": "/w", "target_directory": "/w/target",
      "packages": [
        {"id": "path+file:///w/crates/canbus#0.1.0", "name": "canbus",
         "manifest_path": "/w/crates/canbus/Cargo.toml",
         "dependencies": [],
         "targets": [{"name": "canbus", "kind": ["lib"]},
                     {"name": "mit-sim", "kind": ["bin"]},
                     {"name": "vcan", "kind": ["test"]}]},
        {"id": "path+file:///w/crates/runtime#0.1.0", "name": "runtime",
         "manifest_path": "/w/crates/runtime/Cargo.toml",
         "dependencies": [{"name": "canbus", "kind": null, "path": "/w/crates/canbus"},
                          {"name": "anyhow", "kind": null}],
         "targets": [{"name": "runtime", "kind": ["bin"]},
                     {"name": "vcan", "kind": ["test"]}]},
        {"id": "path+file:///w/crates/sim#0.1.0", "name": "sim",
         "manifest_path": "/w/crates/sim/Cargo.toml",
         "dependencies": [{"name": "canbus", "kind": "dev", "path": "/w/crates/canbus",
                           "features": ["physics"]}],
         "targets": [{"name": "sim", "kind": ["lib"]},
                     {"name": "vcan", "kind": ["test"]}]},
        {"id": "path+file:///w/crates/dircon#0.1.0", "name": "dircon",
         "manifest_path": "/w/crates/dircon/Cargo.toml", "dependencies": [],
         "targets": [{"name": "dircon", "kind": ["bin"]},
                     {"name": "vcan", "kind": ["bench"]}]}
      ]}"#;

    #[test]
    fn finds_vcan_packages_and_the_binaries_their_tests_may_spawn() {
        let mut ws = parse(META).unwrap();
        assert_eq!(ws.root, Path::new("/w"));
        assert_eq!(ws.target_dir, Path::new("/w/target"));
        let names = |ps: Vec<&Package>| ps.iter().map(|p| p.name.clone()).collect::<Vec<_>>();
        assert_eq!(
            names(ws.vcan_packages.iter().collect()),
            ["canbus", "runtime", "sim"]
        );
        assert_eq!(names(ws.bin_packages()), ["canbus", "runtime"]);
        assert_eq!(ws.vcan_packages[0].dir, Path::new("/w/crates/canbus"));
        assert_eq!(ws.vcan_packages[0].bins, ["mit-sim"]);
        assert_eq!(ws.bin_features(), ["canbus/physics"]);

        // sim's tests spawn canbus's mit-sim, built with the feature they ask.
        ws.select(&["sim".into()]).unwrap();
        assert_eq!(names(ws.bin_packages()), ["canbus"]);
        assert_eq!(ws.bin_features(), ["canbus/physics"]);
        let mut ws = parse(META).unwrap();

        // runtime's tests may spawn mit-sim of canbus, its dependency.
        ws.select(&["runtime".into()]).unwrap();
        assert_eq!(names(ws.bin_packages()), ["canbus", "runtime"]);
        assert!(ws.bin_features().is_empty());
        ws.select(&["canbus".into()]).unwrap_err();
        ws.select(&["dircon".into()]).unwrap_err();
    }

    #[test]
    fn a_workspace_without_vcan_targets_has_nothing_to_run() {
        let ws = parse(r#"{"workspace_root": "/w", "target_directory": "/t", "packages": []}"#);
        assert!(ws.unwrap().vcan_packages.is_empty());
    }
}
