//! The editor's frames as the bench times them: eq. 2 in full, then gestures (a drag of one
//! point, a transform of a selection) readied and drawn frame by frame as the editor draws them.

use super::timing::{median, time_ms};
use crate::render::HeadlessRenderer;
use cagefree_core::HandleMode;
use cagefree_core::posing::{Drawn, Frame, MAX_DRAG_POINTS, Posed, PosedMesh, Summation};
use glam::{DQuat, DVec3};

/// Points in the selection whose transform the bench times (issue 18's posing tools).
const SELECTION: usize = 10;

/// Per-frame medians, in milliseconds (see [`super::BenchRow`]).
pub(super) struct FrameFigures {
    pub(super) deform_ms: f64,
    pub(super) deform_normals_ms: f64,
    pub(super) upload_ms: Option<f64>,
    pub(super) drag: GestureFigures,
    pub(super) transform: GestureFigures,
}

/// A gesture's medians: readying it, then per frame eq. 2, normals, and all with the upload.
pub(super) struct GestureFigures {
    pub(super) start_ms: f64,
    pub(super) deform_ms: f64,
    pub(super) normals_ms: f64,
    pub(super) frame_ms: Option<f64>,
}

/// Uploads the frame's vertices to `gpu` if there is one; returns the milliseconds the CPU
/// spent on it.
fn upload(gpu: Option<&mut HeadlessRenderer>, frame: &Frame) -> anyhow::Result<Option<f64>> {
    let Some(gpu) = gpu else {
        return Ok(None);
    };
    let mut uploaded = Ok(());
    let upload_ms = time_ms(|| uploaded = gpu.update_vertices(frame.positions(), frame.normals()));
    uploaded?;
    gpu.finish()?;
    Ok(Some(upload_ms))
}

/// The editor's frames: full eq. 2 to `targets`, then a drag of point 0 (a hull corner) and a
/// transform of a selection of 10 points, frame by frame as the editor draws them.
pub(super) fn frame_figures(
    engine: &mut PosedMesh,
    targets: &[DVec3],
    runs: u32,
    mut gpu: Option<&mut HeadlessRenderer>,
) -> anyhow::Result<FrameFigures> {
    let mut frame = Frame::default();
    let frames = (runs * 3) as usize;
    // Every point nudged, every other frame, so that each frame is drawn anew.
    let nudged: Vec<DVec3> = targets.iter().map(|&p| p + DVec3::splat(1e-4)).collect();
    let (mut deform, mut deform_normals) = (Vec::new(), Vec::new());
    for i in 0..frames {
        let pose = if i % 2 == 0 { &nudged } else { targets };
        let posed = engine.pose(pose, HandleMode::Paper, Summation::Full, &mut frame)?;
        anyhow::ensure!(posed.drawn == Drawn::FullSum, "a new pose was not drawn");
        deform.push(posed.positions_ms);
        deform_normals.push(posed.positions_ms + posed.normals_ms);
    }
    engine.pose(targets, HandleMode::Paper, Summation::Full, &mut frame)?;
    if let Some(gpu) = gpu.as_deref_mut() {
        gpu.set_mesh(frame.positions(), frame.normals(), engine.triangles())?;
        gpu.finish()?;
    }
    let mut upload_samples = Vec::new();
    let drag = drag_of_point_0(engine, &mut frame, targets, runs, |frame| {
        let upload_ms = upload(gpu.as_deref_mut(), frame)?;
        upload_samples.extend(upload_ms);
        Ok(upload_ms)
    })?;
    let selection: Vec<usize> = (targets.len() - SELECTION..targets.len()).collect();
    let median_point =
        selection.iter().map(|&i| targets[i]).sum::<DVec3>() / selection.len() as f64;
    let rotation = DQuat::from_rotation_z(0.2_f64.to_radians());
    let transform = gesture_figures(
        engine,
        &mut frame,
        targets,
        &selection,
        runs,
        |pose, selection| {
            for &i in selection {
                pose[i] = median_point + rotation * (pose[i] - median_point);
            }
        },
        |frame| upload(gpu.as_deref_mut(), frame),
    )?;
    let optional_median = |samples: Vec<f64>| (!samples.is_empty()).then(|| median(samples));
    Ok(FrameFigures {
        deform_ms: median(deform),
        deform_normals_ms: median(deform_normals),
        upload_ms: optional_median(upload_samples),
        drag,
        transform,
    })
}

/// The drag of point 0 (a hull corner) from `targets`, uploaded by `upload`.
fn drag_of_point_0(
    engine: &mut PosedMesh,
    frame: &mut Frame,
    targets: &[DVec3],
    runs: u32,
    upload: impl FnMut(&Frame) -> anyhow::Result<Option<f64>>,
) -> anyhow::Result<GestureFigures> {
    let step = 1e-3 * targets[0].distance(targets[1]);
    let move_on = |pose: &mut [DVec3], _: &[usize]| pose[0].x += step;
    gesture_figures(engine, frame, targets, &[0], runs, move_on, upload)
}

/// [`drag_of_point_0`] on a fresh frame drawn at `targets`, without uploads.
pub(super) fn one_point_drag(
    engine: &mut PosedMesh,
    targets: &[DVec3],
    runs: u32,
) -> anyhow::Result<GestureFigures> {
    let mut frame = Frame::default();
    engine.pose(targets, HandleMode::Paper, Summation::Full, &mut frame)?;
    drag_of_point_0(engine, &mut frame, targets, runs, |_| Ok(None))
}

/// A gesture moving `selection` from `targets` as the editor runs one: readied before the first
/// move (timed `runs` times, each from another pose of the points outside the selection), then
/// `3 runs` frames, each moved on by `move_on` and drawn incrementally (by the drag, or by the
/// full sum beyond [`MAX_DRAG_POINTS`] moving points), then uploaded by
/// `upload` (which returns its milliseconds where there is a GPU).
fn gesture_figures(
    engine: &mut PosedMesh,
    frame: &mut Frame,
    targets: &[DVec3],
    selection: &[usize],
    runs: u32,
    mut move_on: impl FnMut(&mut [DVec3], &[usize]),
    mut upload: impl FnMut(&Frame) -> anyhow::Result<Option<f64>>,
) -> anyhow::Result<GestureFigures> {
    let outside = (0..targets.len())
        .find(|i| !selection.contains(i))
        .ok_or_else(|| anyhow::anyhow!("the selection is every point"))?;
    let mut pose = targets.to_vec();
    let mut start = Vec::new();
    // More points than a drag takes are drawn by the full sum, as in the editor.
    let drags = selection.len() <= MAX_DRAG_POINTS;
    // Successive drags reuse the buffers of the first, as in the editor.
    for run in 0..runs {
        pose[outside] = targets[outside] + DVec3::splat(1e-4 * f64::from(run));
        engine.pose(&pose, HandleMode::Paper, Summation::Full, frame)?;
        let mut ready = false;
        start.push(time_ms(|| {
            ready = engine.prepare_drag(selection, HandleMode::Paper, frame);
        }));
        anyhow::ensure!(
            ready == drags,
            "the drag of {selection:?} was readied: {ready}, expected {drags}"
        );
    }
    let drawn = if drags {
        Drawn::Drag {
            moving: selection.len(),
            started: false,
        }
    } else {
        Drawn::FullSum
    };
    let (mut deform, mut normals, mut whole) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..runs * 3 {
        move_on(&mut pose, selection);
        let posed: Posed = engine.pose(&pose, HandleMode::Paper, Summation::Incremental, frame)?;
        anyhow::ensure!(
            posed.drawn == drawn,
            "the gesture of {selection:?} drew {:?}, not {drawn:?}",
            posed.drawn
        );
        deform.push(posed.positions_ms);
        normals.push(posed.normals_ms);
        if let Some(upload_ms) = upload(frame)? {
            whole.push(posed.positions_ms + posed.normals_ms + upload_ms);
        }
    }
    Ok(GestureFigures {
        start_ms: median(start),
        deform_ms: median(deform),
        normals_ms: median(normals),
        frame_ms: (!whole.is_empty()).then(|| median(whole)),
    })
}
