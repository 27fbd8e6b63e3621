//! The recording's default layout (blueprint): one view per plot, the 3D scene, and the
//! view properties the Rust SDK has no setter for; the application id it is matched by.

use super::*;

/// The Rerun application id of a run's recording: `webdyn:<command>:<solvers>`
/// (`webdyn:whirl:ode-engine`; Rerun's ids allow no `/` or `+`). The viewer keeps one layout per application id (Rerun
/// 0.36 matches blueprints to recordings by application id alone), so the id names what
/// the default layout depends on — the command's plots and which solvers ran — and a
/// second run into the same viewer with another layout gets its own, where one id for
/// every run kept the first run's layout (an empty error plot for an ODE-only run).
pub fn application_id<S: Sample>(run: &RecordedRun<S>) -> String {
    let solvers: Vec<&str> = run.trajectories().iter().map(|t| t.solver.name()).collect();
    format!(
        "{APPLICATION_ID}:{}:{}",
        run.view.command(),
        solvers.join("-")
    )
}

/// The messages of the default blueprint (its store and the command that makes it the
/// application's default), without a recording: logged through a throw-away in-memory
/// stream, of which only the blueprint store's messages are kept. The views' properties
/// the Rust SDK has no setter for (the plots' legends, the 3D view's camera) are logged to
/// the same blueprint store, before the command that activates it.
pub(super) fn blueprint_messages<S: Sample>(
    run: &RecordedRun<S>,
    application_id: &str,
) -> Result<Vec<LogMsg>, RecordError> {
    let (carrier, storage) = RecordingStreamBuilder::new(rerun_application_id(application_id)?)
        .enabled(true)
        .memory()
        .map_err(rerun_error)?;
    let (blueprint, properties) = blueprint(run);
    blueprint
        .send(
            &carrier,
            BlueprintActivation {
                // A default: the viewer uses it for a recording without a layout of its
                // own and on "reset to default blueprint", and leaves a layout the user
                // made alone.
                make_active: false,
                make_default: true,
            },
        )
        .map_err(rerun_error)?;
    let mut messages: Vec<LogMsg> = storage
        .take()
        .into_iter()
        .filter(|m| m.store_id().is_blueprint())
        .collect();
    drop(carrier);
    let Some(store) = messages.first().map(|m| m.store_id().clone()) else {
        return Ok(messages);
    };
    let at = messages
        .iter()
        .position(|m| matches!(m, LogMsg::BlueprintActivationCommand(_)))
        .unwrap_or(messages.len());
    let extra = property_messages(&store, &properties)?;
    messages.splice(at..at, extra);
    Ok(messages)
}

/// A view property of the blueprint: an archetype at `<view's blueprint path>/<name>`, as
/// the Python SDK logs `plot_legend=` and `eye_controls=` (the Rust SDK's setter for them
/// is crate-private in 0.36).
struct ViewProperty {
    path: String,
    batches: Vec<::rerun::SerializedComponentBatch>,
}

impl ViewProperty {
    fn new(view: &ContainerLike, name: &str, archetype: &dyn ::rerun::AsComponents) -> Self {
        let base = match view {
            ContainerLike::View(v) => v.blueprint_path().to_string(),
            _ => String::new(),
        };
        Self {
            path: format!("{base}/{name}"),
            batches: archetype.as_serialized_batches(),
        }
    }
}

/// `properties` as chunks of the blueprint store `store`, on its `blueprint` timeline.
fn property_messages(
    store: &::rerun::external::re_log_types::StoreId,
    properties: &[ViewProperty],
) -> Result<Vec<LogMsg>, RecordError> {
    let (stream, storage) = RecordingStreamBuilder::new(APPLICATION_ID)
        .enabled(true)
        .blueprint()
        .memory()
        .map_err(rerun_error)?;
    // As the SDK's own blueprint stream: no wall-clock times in the file.
    stream.set_log_time_enabled(false);
    stream.set_log_tick_enabled(false);
    stream.set_time_sequence("blueprint", 0);
    for property in properties {
        stream
            .log_serialized_batches(property.path.as_str(), false, property.batches.clone())
            .map_err(rerun_error)?;
    }
    stream.flush_blocking().map_err(rerun_error)?;
    let messages = storage
        .take()
        .into_iter()
        .filter_map(|m| match m {
            LogMsg::ArrowMsg(_, chunk) => Some(LogMsg::ArrowMsg(store.clone(), chunk)),
            _ => None,
        })
        .collect();
    drop(stream);
    Ok(messages)
}

/// Title of the 3D view of the default layout.
pub const SCENE_VIEW_TITLE: &str = "3D scene";

/// The default layout: the 3D scene, two thirds of the width, looking at the whole scene
/// ([`camera`]), beside a column of the plots ([`plots`]), each legend in its corner or
/// hidden; the side panels collapsed so the scene is large; the time panel on `sim_time`.
/// With it, the view properties to log into its store.
fn blueprint<S: Sample>(run: &RecordedRun<S>) -> (Blueprint, Vec<ViewProperty>) {
    let mut properties = Vec::new();
    let plots = plots(run)
        .into_iter()
        .map(|plot| {
            // Explicit paths: entity path filters have no `*` for one level.
            let mut contents: Vec<String> = Vec::new();
            for line in &plot.lines {
                let path = match line {
                    PlotLine::Series { solver, name, .. } => {
                        format!("/plots/{solver}/{}", series_entity(name))
                    }
                    PlotLine::PositionError => "/plots/error/position".to_string(),
                };
                if !contents.contains(&path) {
                    contents.push(path);
                }
            }
            let view: ContainerLike = TimeSeriesView::new(plot.title)
                .with_contents(contents)
                .into();
            let legend = match plot.legend {
                None => PlotLegend::new().with_visible(false),
                Some(corner) => PlotLegend::new()
                    .with_visible(true)
                    .with_corner(match corner {
                        Corner::LeftTop => Corner2D::LeftTop,
                        Corner::RightTop => Corner2D::RightTop,
                        Corner::LeftBottom => Corner2D::LeftBottom,
                        Corner::RightBottom => Corner2D::RightBottom,
                    }),
            };
            properties.push(ViewProperty::new(&view, "PlotLegend", &legend));
            view
        })
        .collect::<Vec<ContainerLike>>();
    let scene: ContainerLike = Spatial3DView::new(SCENE_VIEW_TITLE)
        .with_origin("/world")
        .into();
    let eye = camera(run);
    properties.push(ViewProperty::new(
        &scene,
        "EyeControls3D",
        &EyeControls3D::new()
            .with_kind(Eye3DKind::Orbital)
            .with_position(f32x3(eye.eye))
            .with_look_target(f32x3(eye.target))
            .with_eye_up(f32x3(eye.up)),
    ));
    let blueprint = Blueprint::new(
        Horizontal::new([scene, Vertical::new(plots).into()]).with_column_shares([2.0, 1.0]),
    )
    .with_blueprint_panel(BlueprintPanel::new().with_state(PanelState::Collapsed))
    .with_selection_panel(SelectionPanel::new().with_state(PanelState::Collapsed))
    .with_time_panel(
        TimePanel::new()
            .with_timeline("sim_time")
            .with_state(PanelState::Collapsed),
    );
    (blueprint, properties)
}
