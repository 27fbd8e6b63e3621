//! The default layouts' plots of every motion read at a glance (issue 22, item 2): one
//! plot per quantity, so every line of a plot has the plot's unit; every title carries
//! that unit; legends name the series in words; the continuum web has its force and
//! tension plots; the 3D camera sees the whole scene.
//!
//! The plots are made from the view alone (`record::plots`), so the scenes are loaded and
//! their plots laid out for the solvers that ran, with empty trajectories: no run needed.

use std::path::Path;
use webdyn::motion::{Motion, MotionFn, with_motion};
use webdyn::record::view::{Quantity, Series, View};
use webdyn::record::{Plot, PlotLine, RecordedRun, camera, plots, series};
use webdyn::scene::{self, Overrides};
use webdyn::trajectory::{RunEnd, Sample, Solver, Trajectory};

fn empty<S: Sample>(solver: Solver) -> Trajectory<S> {
    Trajectory {
        solver,
        sample_dt: 1e-3,
        samples: Vec::new(),
        end: RunEnd::Completed,
    }
}

/// What a scene's layouts are, for each solver choice: (solver choice, series, plots).
type Layouts = Vec<(&'static str, Vec<Series>, Vec<Plot>)>;

/// The scene `file` (with `overrides`) laid out for the ODE alone, the engine alone and both.
struct LayOut<'a> {
    file: &'a Path,
    overrides: Overrides,
}

impl MotionFn for LayOut<'_> {
    type Output = (&'static [&'static str], Vec<String>, Layouts);
    fn call<M: Motion>(self) -> Self::Output {
        let scene = M::load(Some(self.file), &self.overrides).unwrap();
        let view: &dyn View<M::Sample> = &scene;
        let (ode, engine) = (empty(Solver::Ode), empty(Solver::Engine));
        let runs = [
            ("ode", RecordedRun::ode(view, &ode)),
            // The engine alone: its trajectory stands where the reference goes.
            ("engine", RecordedRun::ode(view, &engine)),
            (
                "both",
                RecordedRun {
                    view,
                    ode: &ode,
                    engine: Some(&engine),
                },
            ),
        ];
        let columns: Vec<String> = view.columns().into_iter().map(|s| s.name).collect();
        let layouts = runs
            .iter()
            .map(|(choice, run)| (*choice, series(view), plots(run)))
            .collect();
        (M::Sample::COLUMNS, columns, layouts)
    }
}

/// Every motion's scenes as shipped, the continuum web among them, and vibrate with six
/// strings (the strand count is the user's).
fn cases() -> Vec<(String, Layouts, &'static [&'static str], Vec<String>)> {
    let mut cases = Vec::new();
    for (file, motion) in scene::shipped_scenes() {
        let (columns, described, layouts) = with_motion(
            motion,
            LayOut {
                file: &file,
                overrides: Overrides::default(),
            },
        );
        cases.push((file.display().to_string(), layouts, columns, described));
    }
    let fig5a = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/fig5a.toml");
    let mut six = Overrides::default();
    six.text("vibrate.web", "--strings", Some("regular".into()));
    six.number("vibrate.strings", "--strings", Some(6.0));
    let (columns, described, layouts) = with_motion(
        scene::Motion::Vibrate,
        LayOut {
            file: &fig5a,
            overrides: six,
        },
    );
    cases.push(("fig5a --strings 6".into(), layouts, columns, described));
    cases
}

#[test]
fn every_motion_is_among_the_cases() {
    let cases = cases();
    for motion in scene::Motion::ALL {
        assert!(
            scene::shipped_scenes().iter().any(|(_, m)| m == motion),
            "no shipped scene of {}",
            motion.name()
        );
    }
    assert!(
        cases
            .iter()
            .any(|(name, ..)| name.ends_with("continuum.toml"))
    );
}

#[test]
fn a_views_columns_are_the_samples_csv_columns() {
    for (name, _, columns, described) in cases() {
        assert_eq!(described, columns[1..], "{name}");
    }
}

#[test]
fn no_plot_mixes_units_and_every_title_carries_its_unit() {
    for (name, layouts, ..) in cases() {
        for (choice, all, plots) in layouts {
            assert!(!plots.is_empty(), "{name} {choice}");
            for plot in &plots {
                let unit = plot.quantity.unit;
                assert!(
                    plot.title.ends_with(&format!("({unit})")),
                    "{name} {choice}: title {:?} without its unit {unit}",
                    plot.title
                );
                for line in &plot.lines {
                    let PlotLine::Series { name: series, .. } = line else {
                        continue;
                    };
                    let s = all.iter().find(|s| &s.name == series).unwrap();
                    assert_eq!(
                        s.quantity, plot.quantity,
                        "{name} {choice}: {series} ({}) in the plot {:?}",
                        s.quantity.unit, plot.title
                    );
                }
            }
        }
    }
}

#[test]
fn each_quantity_has_one_plot_and_every_plotted_series_is_in_it() {
    for (name, layouts, ..) in cases() {
        for (choice, all, plots) in layouts {
            for (i, a) in plots.iter().enumerate() {
                for b in &plots[i + 1..] {
                    assert_ne!(a.quantity, b.quantity, "{name} {choice}: two plots");
                }
            }
            for s in all.iter().filter(|s| s.plotted) {
                let holding = plots
                    .iter()
                    .filter(|p| {
                        p.lines
                            .iter()
                            .any(|l| matches!(l, PlotLine::Series { name, .. } if *name == s.name))
                    })
                    .count();
                assert_eq!(holding, 1, "{name} {choice}: {} in {holding} plots", s.name);
            }
        }
    }
}

#[test]
fn series_are_named_in_words() {
    for (name, layouts, ..) in cases() {
        for (choice, _, plots) in layouts {
            for plot in &plots {
                // Words, not the CSV's snake_case keys ("theta_dot", "mode_energy").
                assert!(
                    !plot.title.contains('_'),
                    "{name} {choice}: {:?}",
                    plot.title
                );
                for line in &plot.lines {
                    if let PlotLine::Series { label, .. } = line {
                        assert!(!label.contains('_'), "{name} {choice}: legend {label:?}");
                    }
                }
            }
        }
    }
}

#[test]
fn the_continuum_web_plots_its_force_and_its_tension() {
    let (_, layouts, ..) = cases()
        .into_iter()
        .find(|(name, ..)| name.ends_with("continuum.toml"))
        .unwrap();
    let (_, _, plots) = &layouts[0];
    let units: Vec<(&str, &str)> = plots
        .iter()
        .map(|p| (p.quantity.name, p.quantity.unit))
        .collect();
    assert!(units.contains(&(Quantity::FORCE.name, "N")), "{units:?}");
    assert!(units.contains(&("tension", "N/rad")), "{units:?}");
}

#[test]
fn the_solvers_a_plot_shows_are_in_its_title() {
    for (name, layouts, ..) in cases() {
        for (choice, _, plots) in layouts {
            for plot in &plots {
                let prefix = plot.title.split(':').next().unwrap();
                for line in &plot.lines {
                    if let PlotLine::Series { solver, .. } = line {
                        assert!(
                            prefix.contains(solver.name()),
                            "{name} {choice}: {solver} in {:?}",
                            plot.title
                        );
                    }
                }
            }
        }
    }
}

/// A run of `file` through the ODE: the camera of its layout.
struct Framed<'a>(&'a Path);

impl MotionFn for Framed<'_> {
    type Output = Vec<String>;
    fn call<M: Motion>(self) -> Self::Output {
        let mut overrides = Overrides::default();
        overrides.number("run.t_end", "--t-end", Some(0.3));
        let scene = M::load(Some(self.0), &overrides).unwrap();
        let ode = scene.solve_ode(&scene.ode_settings()).trajectory;
        let run = RecordedRun::ode(&scene, &ode);
        let eye = camera(&run);
        let distance = (0..3)
            .map(|k| (eye.eye[k] - eye.target[k]).powi(2))
            .sum::<f64>()
            .sqrt();
        // Every drawn point within a cone of half-angle 27.5° (Rerun's default 55° field
        // of view) about the line of sight.
        let mut outside = Vec::new();
        let axis = [0, 1, 2].map(|k| (eye.target[k] - eye.eye[k]) / distance);
        let mut check = |p: [f64; 3], what: &str| {
            let d = [0, 1, 2].map(|k| p[k] - eye.eye[k]);
            let along: f64 = (0..3).map(|k| d[k] * axis[k]).sum();
            let off = ((0..3).map(|k| d[k] * d[k]).sum::<f64>() - along * along)
                .max(0.0)
                .sqrt();
            if along <= 0.0 || off / along > 27.5f64.to_radians().tan() {
                outside.push(format!("{what} {p:?}"));
            }
        };
        let fixed = scene.fixed();
        for a in &fixed.anchors {
            check(*a, "anchor");
        }
        for s in &ode.samples {
            let pose = scene.pose(s);
            check(pose.body, "body");
            for l in &pose.legs {
                check(l[1], "leg tip");
            }
            for strand in &pose.strands {
                check(strand.anchor, "strand end");
            }
        }
        // The line of sight is never in the plane of a web in z = 0 (a web seen edge-on):
        // at least 25° out of it (30° for a flat scene, ~29° from the three-quarter view of
        // a scene whose body leaves the plane).
        let normal_z = axis[2].abs();
        // A web: anchors in z = 0 that span the plane (a single strand's two anchors, as
        // §2.2's strand as a network, are a line, seen from any side but along it).
        let spans_plane = fixed.anchors.iter().any(|a| {
            fixed.anchors.iter().any(|b| {
                let (u, v) = ([b[0] - a[0], b[1] - a[1]], fixed.anchors[0]);
                let w = [v[0] - a[0], v[1] - a[1]];
                (u[0] * w[1] - u[1] * w[0]).abs() > 1e-12
            })
        });
        let flat_z = fixed.anchors.iter().all(|a| a[2].abs() < 1e-9) && spans_plane;
        if flat_z && normal_z < 25f64.to_radians().sin() {
            outside.push(format!(
                "a web in z = 0 seen from {normal_z:.2} out of its plane"
            ));
        }
        outside
    }
}

#[test]
fn the_3d_view_sees_the_whole_scene_of_every_motion() {
    for (file, motion) in scene::shipped_scenes() {
        let outside = with_motion(motion, Framed(&file));
        assert!(
            outside.is_empty(),
            "{}: out of view: {:?}",
            file.display(),
            &outside[..outside.len().min(5)]
        );
    }
}
