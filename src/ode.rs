//! The ODE crate behind one small interface: integrate a system to a fixed sample grid,
//! locate events exactly, and let an event switch the model or stop the run.
//!
//! The solver is `differential-equations`' Verner 9(8) pair with its ninth-order
//! interpolant (`rkv989e`: adaptive step, dense output). Not the crate's DOP853: its dense
//! output is far less accurate than its steps — on a harmonic oscillator at rtol 1e-10 the
//! step ends are good to 6e-11 but interpolated points only to 4.7e-7, while rkv989e gives
//! 6e-12 at both for 1.6× the function evaluations (docs/validation.md). Every sample and
//! every event time here comes from the dense output, so its accuracy is what matters.
//!
//! We drive the solver through our own [`Solout`] rather than the crate's `EventSolout`:
//! that one skips root detection on the first accepted step and cannot change the state at
//! an event, while the shake needs both (a turning point can fall in the first step, and
//! the leg angle is switched there). Events are located on the dense output by Brent's
//! method.

use crate::trajectory::RunEnd;
use differential_equations::control::ControlFlag;
use differential_equations::interpolate::Interpolation;
use differential_equations::ode::{ODE, solve_ode};
use differential_equations::prelude::ExplicitRungeKutta;
use differential_equations::solout::Solout;
use differential_equations::solution::Solution;
use nalgebra::SVector;

/// A state vector of `N` components.
pub type State<const N: usize> = SVector<f64, N>;

/// Accuracy and grid of one integration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OdeSettings {
    /// Relative tolerance of the adaptive step control (dimensionless).
    pub rtol: f64,
    /// Absolute tolerance, in the units of each state component.
    pub atol: f64,
    /// Spacing of the output samples, s; samples are at `k * sample_dt` from `t0`.
    pub sample_dt: f64,
    /// Largest step the solver may take, s (events closer together than this can be missed).
    pub max_step: f64,
}

impl Default for OdeSettings {
    fn default() -> Self {
        Self {
            rtol: 1e-10,
            atol: 1e-12,
            sample_dt: 1e-3,
            max_step: f64::INFINITY,
        }
    }
}

/// What an event handler asks for when one of its event functions crosses zero.
#[derive(Debug, Clone, PartialEq)]
pub enum EventAction<const N: usize> {
    /// Restart the integration at the event with this state (the same one, or one with a
    /// switched mode component). Restarting keeps the method's order across the kink.
    Restart(State<N>),
    /// End the run at the event.
    Stop,
}

/// Event functions `g_i(t, y)` watched for sign changes, and what to do at each root.
pub trait Events<const N: usize> {
    /// Number of event functions.
    fn count(&self) -> usize;
    /// Value of event function `index` at `(t, y)`.
    fn value(&self, index: usize, t: f64, y: &State<N>) -> f64;
    /// Called at a located root of function `index`, with the state there.
    fn on_event(&mut self, index: usize, t: f64, y: &State<N>) -> EventAction<N>;
}

/// No events: a plain integration.
pub struct NoEvents;

impl<const N: usize> Events<N> for NoEvents {
    fn count(&self) -> usize {
        0
    }
    fn value(&self, _: usize, _: f64, _: &State<N>) -> f64 {
        0.0
    }
    fn on_event(&mut self, _: usize, _: f64, y: &State<N>) -> EventAction<N> {
        EventAction::Restart(*y)
    }
}

/// How an integration ended.
#[derive(Debug, Clone, PartialEq)]
pub enum OdeEnd<const N: usize> {
    /// Reached the final time.
    Completed,
    /// An event handler stopped the run at time `t` in state `y`.
    Stopped { t: f64, y: State<N> },
    /// The state stopped being finite at (or just before) time `t`.
    NonFinite { t: f64 },
    /// The solver gave up (step size underflow, too many steps) at time `t`.
    SolverFailed { t: f64, message: String },
    /// A stop was requested ([`crate::interrupt`], Ctrl-C); `t` is the start of the step
    /// that saw it, and the samples up to `t` are kept.
    Interrupted { t: f64 },
}

impl<const N: usize> OdeEnd<N> {
    /// The trajectory's [`RunEnd`] for this end; a stop by an event counts as completed
    /// (models whose events mean more, like the shake's halt, map it themselves).
    pub fn run_end(&self) -> RunEnd {
        match self {
            OdeEnd::Completed | OdeEnd::Stopped { .. } => RunEnd::Completed,
            OdeEnd::NonFinite { t } => RunEnd::Failed {
                t: *t,
                reason: "the state became non-finite".into(),
            },
            OdeEnd::SolverFailed { t, message } => RunEnd::Failed {
                t: *t,
                reason: message.clone(),
            },
            OdeEnd::Interrupted { t } => RunEnd::Failed {
                t: *t,
                reason: "interrupted".into(),
            },
        }
    }
}

/// A located event: which function, when, and the state there (before the handler acted).
#[derive(Debug, Clone, PartialEq)]
pub struct LocatedEvent<const N: usize> {
    /// Index of the event function that crossed zero.
    pub index: usize,
    /// Time of the root, s.
    pub t: f64,
    /// State at the root.
    pub y: State<N>,
}

/// Everything one integration produced.
#[derive(Debug, Clone)]
pub struct OdeRun<const N: usize> {
    /// Sample times, s (`k * sample_dt` from `t0`, up to the end of the run).
    pub t: Vec<f64>,
    /// States at the sample times.
    pub y: Vec<State<N>>,
    /// Every located event, in time order.
    pub events: Vec<LocatedEvent<N>>,
    /// How the run ended.
    pub end: OdeEnd<N>,
    /// Accepted solver steps.
    pub steps: usize,
    /// Evaluations of the right-hand side.
    pub rhs_evaluations: usize,
}

/// The right-hand side, counting its evaluations.
struct RhsFn<F> {
    rhs: F,
    evaluations: std::cell::Cell<usize>,
}

impl<F, const N: usize> ODE<f64, State<N>> for RhsFn<F>
where
    F: Fn(f64, &State<N>) -> State<N>,
{
    fn diff(&self, t: f64, y: &State<N>, dydt: &mut State<N>) {
        self.evaluations.set(self.evaluations.get() + 1);
        *dydt = (self.rhs)(t, y);
    }
}

/// The output strategy: grid samples from the dense output, event location, restarts.
struct GridSolout<'a, const N: usize, E: Events<N>> {
    t0: f64,
    sample_dt: f64,
    next_sample: usize,
    t_end: f64,
    events: &'a mut E,
    /// g_i at the end of the previous step; 0 means "sign not yet known" (just after a
    /// restart at a root of g_i), and such a function is not tested on the next step.
    last_g: Vec<f64>,
    run: OdeRun<N>,
}

impl<const N: usize, E: Events<N>> GridSolout<'_, N, E> {
    fn sample_time(&self, k: usize) -> f64 {
        self.t0 + k as f64 * self.sample_dt
    }

    /// Emit every grid sample in `(.., t_upto]` from the step's interpolant.
    fn emit_until<I>(&mut self, t_upto: f64, t_curr: f64, y_curr: &State<N>, interp: &mut I)
    where
        I: Interpolation<f64, State<N>> + ?Sized,
    {
        // Grid points within 1e-9 of a step's end are taken from the step's end state, so
        // a grid point that equals t_end is never lost to rounding.
        let slack = 1e-9 * self.sample_dt;
        loop {
            let ts = self.sample_time(self.next_sample);
            if ts > t_upto + slack || ts > self.t_end + slack {
                break;
            }
            let y = if (ts - t_curr).abs() <= slack {
                *y_curr
            } else {
                match interp.interpolate(ts) {
                    Ok(y) => y,
                    Err(_) => break,
                }
            };
            self.run.t.push(ts);
            self.run.y.push(y);
            self.next_sample += 1;
        }
    }

    /// Brent's method on `g_index(t, y(t))` over `[a, b]` with `g(a) * g(b) < 0`.
    fn locate<I>(
        &self,
        index: usize,
        mut a: f64,
        mut b: f64,
        mut fa: f64,
        mut fb: f64,
        interp: &mut I,
    ) -> f64
    where
        I: Interpolation<f64, State<N>> + ?Sized,
    {
        let g = |t: f64, interp: &mut I| -> f64 {
            match interp.interpolate(t) {
                Ok(y) => self.events.value(index, t, &y),
                Err(_) => f64::NAN,
            }
        };
        if fa.abs() < fb.abs() {
            std::mem::swap(&mut a, &mut b);
            std::mem::swap(&mut fa, &mut fb);
        }
        let (mut c, mut fc) = (a, fa);
        let mut d = b - a;
        let mut e = d;
        for _ in 0..100 {
            if fb == 0.0 {
                return b;
            }
            if fb.signum() == fc.signum() {
                c = a;
                fc = fa;
                d = b - a;
                e = d;
            }
            if fc.abs() < fb.abs() {
                a = b;
                b = c;
                c = a;
                fa = fb;
                fb = fc;
                fc = fa;
            }
            let tol = 4.0 * f64::EPSILON * b.abs() + 1e-15;
            let m = 0.5 * (c - b);
            if m.abs() <= tol {
                return b;
            }
            if e.abs() >= tol && fa.abs() > fb.abs() {
                let s = fb / fa;
                let (mut p, mut q) = if a == c {
                    (2.0 * m * s, 1.0 - s)
                } else {
                    let q0 = fa / fc;
                    let r = fb / fc;
                    (
                        s * (2.0 * m * q0 * (q0 - r) - (b - a) * (r - 1.0)),
                        (q0 - 1.0) * (r - 1.0) * (s - 1.0),
                    )
                };
                if p > 0.0 {
                    q = -q;
                } else {
                    p = -p;
                }
                if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                    e = d;
                    d = p / q;
                } else {
                    d = m;
                    e = m;
                }
            } else {
                d = m;
                e = m;
            }
            a = b;
            fa = fb;
            b += if d.abs() > tol { d } else { tol.copysign(m) };
            fb = g(b, interp);
            if fb.is_nan() {
                return a;
            }
        }
        b
    }
}

impl<const N: usize, E: Events<N>> Solout<f64, State<N>> for GridSolout<'_, N, E> {
    fn solout<I>(
        &mut self,
        t_curr: f64,
        t_prev: f64,
        y_curr: &State<N>,
        _y_prev: &State<N>,
        interp: &mut I,
        _solution: &mut Solution<f64, State<N>>,
    ) -> ControlFlag<f64, State<N>>
    where
        I: Interpolation<f64, State<N>> + ?Sized,
    {
        if !y_curr.iter().all(|v| v.is_finite()) {
            // Keep what was valid: samples before the step that went non-finite.
            self.run.end = OdeEnd::NonFinite { t: t_curr };
            return ControlFlag::Terminate;
        }
        if crate::interrupt::requested() {
            // Stop before using this step: its samples and events are not located yet,
            // and everything before it is already on the grid.
            self.run.end = OdeEnd::Interrupted { t: t_prev };
            return ControlFlag::Terminate;
        }
        if t_curr == t_prev {
            // The initial call (or a restart): the sample at t0 and the signs of g.
            self.emit_until(t_curr, t_curr, y_curr, interp);
            for (i, g) in self.last_g.iter_mut().enumerate() {
                *g = self.events.value(i, t_curr, y_curr);
            }
            return ControlFlag::Continue;
        }
        self.run.steps += 1;
        // The earliest sign change of any event function in this step.
        let mut first: Option<(usize, f64)> = None;
        for i in 0..self.events.count() {
            let g_prev = self.last_g[i];
            let g_curr = self.events.value(i, t_curr, y_curr);
            if g_prev != 0.0 && g_curr != 0.0 && g_prev.signum() != g_curr.signum() {
                let root = self.locate(i, t_prev, t_curr, g_prev, g_curr, interp);
                if first.is_none_or(|(_, t)| root < t) {
                    first = Some((i, root));
                }
            }
        }
        let Some((index, t_event)) = first else {
            self.emit_until(t_curr, t_curr, y_curr, interp);
            for i in 0..self.events.count() {
                self.last_g[i] = self.events.value(i, t_curr, y_curr);
            }
            return ControlFlag::Continue;
        };
        let y_event = interp.interpolate(t_event).unwrap_or(*y_curr);
        self.emit_until(t_event, t_event, &y_event, interp);
        self.run.events.push(LocatedEvent {
            index,
            t: t_event,
            y: y_event,
        });
        match self.events.on_event(index, t_event, &y_event) {
            EventAction::Stop => {
                self.run.end = OdeEnd::Stopped {
                    t: t_event,
                    y: y_event,
                };
                ControlFlag::Terminate
            }
            EventAction::Restart(y_new) => {
                for i in 0..self.events.count() {
                    self.last_g[i] = if i == index {
                        0.0
                    } else {
                        self.events.value(i, t_event, &y_new)
                    };
                }
                ControlFlag::ModifyState(t_event, y_new)
            }
        }
    }
}

/// Integrate `dy/dt = rhs(t, y)` from `(t0, y0)` to `t_end`, sampling every
/// `settings.sample_dt`, locating the roots of `events` and acting on them.
///
/// Never panics on bad numbers: a non-finite state or a solver failure ends the run with
/// the samples gathered so far and an [`OdeEnd`] that says why.
pub fn integrate<const N: usize, F, E>(
    rhs: F,
    t0: f64,
    y0: State<N>,
    t_end: f64,
    settings: &OdeSettings,
    events: &mut E,
) -> OdeRun<N>
where
    F: Fn(f64, &State<N>) -> State<N>,
    E: Events<N>,
{
    let count = events.count();
    let mut solout = GridSolout {
        t0,
        sample_dt: settings.sample_dt,
        next_sample: 0,
        t_end,
        events,
        last_g: vec![0.0; count],
        run: OdeRun {
            t: Vec::new(),
            y: Vec::new(),
            events: Vec::new(),
            end: OdeEnd::Completed,
            steps: 0,
            rhs_evaluations: 0,
        },
    };
    if !y0.iter().all(|v| v.is_finite()) {
        solout.run.end = OdeEnd::NonFinite { t: t0 };
        return solout.run;
    }
    let system = RhsFn {
        rhs,
        evaluations: std::cell::Cell::new(0),
    };
    let mut method = ExplicitRungeKutta::rkv989e()
        .rtol(settings.rtol)
        .atol(settings.atol)
        .max_steps(50_000_000);
    if settings.max_step.is_finite() {
        method = method.h_max(settings.max_step);
    }
    let result = solve_ode(&mut method, &system, t0, t_end, &y0, &mut solout);
    let mut run = solout.run;
    run.rhs_evaluations = system.evaluations.get();
    if let Err(error) = result {
        use differential_equations::error::Error;
        // Where the solver gave up, when it says; else the last good sample.
        let t = match &error {
            Error::MaxSteps { t, .. } | Error::StepSize { t, .. } | Error::Stiffness { t, .. } => {
                *t
            }
            _ => run.t.last().copied().unwrap_or(t0),
        };
        if !matches!(
            run.end,
            OdeEnd::NonFinite { .. } | OdeEnd::Interrupted { .. }
        ) {
            run.end = OdeEnd::SolverFailed {
                t,
                message: format!("{error}"),
            };
        }
    }
    // A failure before the first step still leaves the initial state as the first sample.
    if run.t.is_empty() {
        run.t.push(t0);
        run.y.push(y0);
    }
    run
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn oscillator(_: f64, y: &State<2>) -> State<2> {
        State::<2>::new(y[1], -y[0])
    }

    /// Zero crossings of cos t: events at π/2 + nπ, counted and restarted.
    struct Crossings(Vec<f64>);
    impl Events<2> for Crossings {
        fn count(&self) -> usize {
            1
        }
        fn value(&self, _: usize, _: f64, y: &State<2>) -> f64 {
            y[0]
        }
        fn on_event(&mut self, _: usize, t: f64, y: &State<2>) -> EventAction<2> {
            self.0.push(t);
            EventAction::Restart(*y)
        }
    }

    #[test]
    fn events_are_located_on_the_dense_output_including_the_first_step() {
        let settings = OdeSettings {
            rtol: 1e-12,
            atol: 1e-14,
            sample_dt: 0.01,
            max_step: f64::INFINITY,
        };
        let mut events = Crossings(Vec::new());
        // Starting just before the first root puts it in the first step.
        let t0 = PI / 2.0 - 1e-3;
        let run = integrate(
            oscillator,
            t0,
            State::<2>::new(t0.cos(), -t0.sin()),
            t0 + 10.0,
            &settings,
            &mut events,
        );
        assert_eq!(run.end, OdeEnd::Completed);
        assert_eq!(events.0.len(), 4, "{:?}", events.0);
        for (n, t) in events.0.iter().enumerate() {
            assert!(
                (t - (PI / 2.0 + n as f64 * PI)).abs() < 1e-10,
                "root {n} at {t}"
            );
        }
        // Samples on the grid from t0, matching cos t.
        for (t, y) in run.t.iter().zip(&run.y) {
            assert!((y[0] - t.cos()).abs() < 1e-9);
        }
        assert_eq!(run.t.len(), 1001);
    }

    struct StopAtSecond(usize);
    impl Events<2> for StopAtSecond {
        fn count(&self) -> usize {
            1
        }
        fn value(&self, _: usize, _: f64, y: &State<2>) -> f64 {
            y[1]
        }
        fn on_event(&mut self, _: usize, _: f64, y: &State<2>) -> EventAction<2> {
            self.0 += 1;
            if self.0 == 2 {
                EventAction::Stop
            } else {
                EventAction::Restart(-*y)
            }
        }
    }

    #[test]
    fn an_event_can_change_the_state_or_stop_the_run() {
        let settings = OdeSettings {
            rtol: 1e-12,
            atol: 1e-14,
            sample_dt: 0.01,
            max_step: f64::INFINITY,
        };
        // y = sin t: ẏ = 0 at t = π/2, where the handler flips the state to y = −1; the
        // flipped motion is −sin t, whose next turning point is t = 3π/2 with y = +1, where
        // the handler stops the run.
        let run = integrate(
            oscillator,
            0.0,
            State::<2>::new(0.0, 1.0),
            20.0,
            &settings,
            &mut StopAtSecond(0),
        );
        let OdeEnd::Stopped { t, y } = run.end else {
            panic!("{:?}", run.end)
        };
        assert!((t - 3.0 * PI / 2.0).abs() < 1e-9, "{t}");
        assert!((y[0] - 1.0).abs() < 1e-9, "{y:?}");
        assert!(*run.t.last().unwrap() <= t);
    }

    #[test]
    fn a_non_finite_state_ends_the_run_with_the_valid_samples() {
        // ẏ = y² from 1 blows up at t = 1.
        let settings = OdeSettings {
            rtol: 1e-8,
            atol: 1e-10,
            sample_dt: 0.01,
            max_step: f64::INFINITY,
        };
        let run = integrate(
            |_, y: &State<1>| State::<1>::new(y[0] * y[0]),
            0.0,
            State::<1>::new(1.0),
            2.0,
            &settings,
            &mut NoEvents,
        );
        assert!(
            matches!(
                run.end,
                OdeEnd::NonFinite { .. } | OdeEnd::SolverFailed { .. }
            ),
            "{:?}",
            run.end
        );
        assert!(run.t.len() > 50 && *run.t.last().unwrap() < 1.0);
        assert!(run.y.iter().all(|y| y[0].is_finite()));
        let nan = integrate(
            oscillator,
            0.0,
            State::<2>::new(f64::NAN, 0.0),
            1.0,
            &settings,
            &mut NoEvents,
        );
        assert_eq!(nan.end, OdeEnd::NonFinite { t: 0.0 });
    }
}
