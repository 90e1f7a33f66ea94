//! The time history of an impact, streamed as CSV rows to any writer (never held in memory).

use adhfit_core::impact::{EventKind, Mode, Observer, Sample, OM, VN, VX, X};
use adhfit_core::real::Real;
use std::io::Write;

/// CSV header of a trace; SI units in the names.
pub const HEADER: [&str; 15] = [
    "model",
    "t_s",
    "h_m",
    "f_n_N",
    "f_t_N",
    "delta_m",
    "delta_el_m",
    "x_m",
    "z_m",
    "v_x_m_s",
    "v_z_m_s",
    "omega_rad_s",
    "branch",
    "stick",
    "event",
];

/// Observer that writes one CSV row per accepted step and per event.
pub struct TraceWriter<W: Write> {
    out: csv::Writer<W>,
    model: String,
    error: Option<csv::Error>,
}

impl<W: Write> TraceWriter<W> {
    /// A writer that writes the header first.
    pub fn new(w: W) -> Self {
        let mut out = csv::Writer::from_writer(w);
        let error = out.write_record(HEADER).err();
        TraceWriter {
            out,
            model: String::new(),
            error,
        }
    }

    /// Sets the model name written in the first column of the following rows.
    pub fn set_model(&mut self, name: &str) {
        self.model = name.to_string();
    }

    /// Flushes and returns the writer, or the first write error.
    pub fn finish(mut self) -> std::result::Result<W, csv::Error> {
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        self.out.flush()?;
        self.out
            .into_inner()
            .map_err(|e| csv::Error::from(e.into_error()))
    }

    fn row<T: Real>(&mut self, s: &Sample<'_, T>, event: &str) {
        if self.error.is_some() {
            return;
        }
        let y = s.y;
        let num = |v: f64| format!("{v:e}");
        let rec = [
            self.model.clone(),
            num(s.t.re()),
            num(y[adhfit_core::impact::H].re()),
            num(s.forces.f_n.re()),
            num(s.forces.f_t.re()),
            num(s.delta().re()),
            num(s.delta_el().re()),
            num(y[X].re()),
            num(s.scene.z0 - y[adhfit_core::impact::H].re()),
            num(y[VX].re()),
            num(-y[VN].re()),
            num(y[OM].re()),
            s.mode.branch.name().to_string(),
            s.mode.stick.map_or("none", |m| m.name()).to_string(),
            event.to_string(),
        ];
        if let Err(e) = self.out.write_record(&rec) {
            self.error = Some(e);
        }
    }
}

impl<T: Real, W: Write> Observer<T> for TraceWriter<W> {
    fn sample(&mut self, s: &Sample<'_, T>) {
        self.row(s, "");
    }

    fn event(&mut self, kind: EventKind, s: &Sample<'_, T>, _next: &Mode<T>) {
        self.row(s, event_name(kind));
    }
}

/// The name of an event in traces: the characteristic point's letter where there is one.
pub(super) fn event_name(kind: EventKind) -> &'static str {
    match kind {
        EventKind::Start => "S",
        EventKind::ContactStart => "L",
        EventKind::MaxOverlap => "U",
        EventKind::Reload => "reload",
        EventKind::ContactEnd => "A",
        EventKind::RangeExit => "D",
        EventKind::StickToSlip => "stick_to_slip",
        EventKind::SlipToStick => "slip_to_stick",
        EventKind::FrictionVanishes => "G",
        EventKind::FrictionRestored => "friction_restored",
        EventKind::TangentialPeak => "peak_f_t",
        EventKind::TangentialZero => "zero_f_t",
        EventKind::Stuck => "stuck",
    }
}
