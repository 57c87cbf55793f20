//! Semantic checks of a parsed case: ranges, references between sections, geometry. Every
//! error names the file, the key path and the problem; the checks run in the order of the
//! sections below, and the first failure is reported.

use super::{Case, Shape, StepControl, BYTES_PER_PARTICLE, CASE_VERSION, MAX_PARTICLES};
use crate::error::{finite, non_negative, positive, CaseError};
use crate::surface::SurfaceTension;

type Checked = Result<(), CaseError>;

fn side_name(s: super::Side) -> &'static str {
    match s {
        super::Side::Left => "left",
        super::Side::Right => "right",
        super::Side::Bottom => "bottom",
        super::Side::Top => "top",
    }
}

impl Case {
    /// Semantic checks; every error names the key.
    pub fn validate(&self, file: &str) -> Checked {
        self.check_header(file)?;
        self.check_domain(file)?;
        self.check_numerics(file)?;
        self.check_walls(file)?;
        self.check_periodic(file)?;
        self.check_phases(file)?;
        self.check_blocks(file)?;
        self.check_particle_count(file)?;
        self.check_time(file)?;
        self.check_physics(file)?;
        self.check_initial(file)?;
        positive(file, "health.density_band", self.health.density_band)?;
        positive(file, "health.guard_rate", self.health.guard_rate)?;
        non_negative(file, "health.domain_margin", self.health.domain_margin)
    }

    fn check_header(&self, file: &str) -> Checked {
        if self.version != CASE_VERSION {
            return bad(
                file,
                "version",
                format!(
                    "this solver reads case format version {CASE_VERSION}, the file says {}",
                    self.version
                ),
            );
        }
        if self.name.trim().is_empty() {
            return bad(file, "name", "must not be empty".into());
        }
        Ok(())
    }

    fn check_domain(&self, file: &str) -> Checked {
        for k in 0..2 {
            for (key, v) in [
                ("domain.min", self.domain.min[k]),
                ("domain.max", self.domain.max[k]),
            ] {
                finite(file, &format!("{key}[{k}]"), v)?;
            }
            if self.domain.max[k] <= self.domain.min[k] {
                return bad(
                    file,
                    &format!("domain.max[{k}]"),
                    format!(
                        "must be greater than domain.min[{k}] = {}, got {}",
                        self.domain.min[k], self.domain.max[k]
                    ),
                );
            }
        }
        Ok(())
    }

    fn check_numerics(&self, file: &str) -> Checked {
        let n = &self.numerics;
        positive(file, "numerics.dx", n.dx)?;
        positive(file, "numerics.eta", n.eta)?;
        if n.eta < 0.5 || n.eta > 4.0 {
            return bad(
                file,
                "numerics.eta",
                format!("must lie in [0.5, 4] (h/Δx), got {}", n.eta),
            );
        }
        non_negative(
            file,
            "numerics.artificial_viscosity",
            n.artificial_viscosity,
        )?;
        non_negative(file, "numerics.density_diffusion", n.density_diffusion)?;
        non_negative(file, "numerics.neighbour_skin", n.neighbour_skin)?;
        if n.neighbour_skin > 1.0 {
            return bad(
                file,
                "numerics.neighbour_skin",
                format!(
                    "must be at most 1 (a fraction of the support 2h), got {}",
                    n.neighbour_skin
                ),
            );
        }
        if n.verlet_reset == 0 {
            return bad(file, "numerics.verlet_reset", "must be at least 1".into());
        }
        if let Some(sp) = &n.pressure_split {
            if self.phase_index(&sp.phase).is_none() {
                return bad(
                    file,
                    "numerics.pressure_split.phase",
                    format!("names no phase of the file: {:?}", sp.phase),
                );
            }
            finite(file, "numerics.pressure_split.surface", sp.surface)?;
        }
        if n.viscosity_transpose && n.viscosity != crate::case::Viscosity::Morris1997 {
            return bad(
                file,
                "numerics.viscosity_transpose",
                "needs viscosity = \"morris1997\" (the Eq. 5 stress already holds the whole \
                 viscous stress)"
                    .into(),
            );
        }
        if let Some(s) = &n.shifting {
            s.validate(file, "numerics.shifting")?;
        }
        if let Some(t) = &n.transport_velocity {
            if n.shifting.is_some() {
                return bad(
                    file,
                    "numerics.transport_velocity",
                    "cannot be combined with numerics.shifting (both move the particles \
                     off their velocity: choose one)"
                        .into(),
                );
            }
            let names: Vec<&str> = self.phases.iter().map(|p| p.name.as_str()).collect();
            t.validate(file, "numerics.transport_velocity", &names)?;
        }
        Ok(())
    }

    fn check_walls(&self, file: &str) -> Checked {
        if let Some(l) = self.walls.layers {
            if l == 0 || l > 16 {
                return bad(file, "walls.layers", format!("must lie in 1..=16, got {l}"));
            }
        }
        for (side, v) in &self.walls.velocity {
            let key = format!("walls.velocity.{}", side_name(*side));
            if !self.walls.sides.contains(side) {
                return bad(file, &key, "is given for a side without a wall".into());
            }
            for (k, x) in v.iter().enumerate() {
                finite(file, &format!("{key}[{k}]"), *x)?;
            }
            if v[side.axis()] != 0.0 {
                return bad(
                    file,
                    &key,
                    format!(
                        "must be tangential to the wall (component [{}] = 0): wall particles keep their places, got {:?}",
                        side.axis(),
                        v
                    ),
                );
            }
        }
        Ok(())
    }

    /// Periodic pairs: opposite sides, without walls, each axis once, and a length that
    /// holds three kernel supports and, on the square lattice, is a whole number of Δx.
    fn check_periodic(&self, file: &str) -> Checked {
        let mut seen = [false; 2];
        for (i, pair) in self.boundaries.periodic.iter().enumerate() {
            let key = format!("boundaries.periodic[{i}]");
            let [a, b] = *pair;
            if b != a.opposite() {
                return bad(
                    file,
                    &key,
                    format!(
                        "[\"{}\", \"{}\"] do not pair: a periodic pair is [\"left\", \"right\"] or [\"bottom\", \"top\"]",
                        side_name(a),
                        side_name(b)
                    ),
                );
            }
            let k = a.axis();
            if seen[k] {
                return bad(file, &key, "repeats an axis already periodic".into());
            }
            seen[k] = true;
            if let Some(s) = [a, b].into_iter().find(|s| self.walls.sides.contains(s)) {
                return bad(
                    file,
                    &key,
                    format!(
                        "side \"{}\" is also in walls.sides: a side is a wall or periodic, not both",
                        side_name(s)
                    ),
                );
            }
            let len = self.domain.max[k] - self.domain.min[k];
            let cells = len / self.numerics.dx;
            // The hexagonal lattice fits its spacings to the box, so it closes up anyway.
            let square = self.numerics.lattice == super::LatticeKind::Square;
            if square && (cells - cells.round()).abs() > 1e-6 * cells.max(1.0) {
                return bad(
                    file,
                    &key,
                    format!(
                        "the domain's length {len} along the pair is not a whole number of Δx = {} ({cells:.4} spacings): the lattice would not close up",
                        self.numerics.dx
                    ),
                );
            }
            let support = 2.0 * self.numerics.eta * self.numerics.dx;
            if len < 3.0 * support {
                return bad(
                    file,
                    &key,
                    format!(
                        "the domain's length {len} along the pair holds fewer than three kernel supports 2ηΔx = {support}"
                    ),
                );
            }
        }
        Ok(())
    }

    /// The phases, after every block's phase is known to exist (so that a misspelt block
    /// phase is named as such, not as a phase used by no block).
    fn check_phases(&self, file: &str) -> Checked {
        if self.phases.is_empty() {
            return bad(file, "phases", "at least one phase is needed".into());
        }
        if self.phases.len() > 255 {
            return bad(file, "phases", "at most 255 phases".into());
        }
        for (i, b) in self.blocks.iter().enumerate() {
            self.check_phase_name(file, &format!("blocks[{i}].phase"), &b.phase)?;
        }
        for (i, p) in self.phases.iter().enumerate() {
            let k = |s: &str| format!("phases[{i}].{s}");
            if p.name.trim().is_empty() {
                return bad(file, &k("name"), "must not be empty".into());
            }
            if self.phases[..i].iter().any(|q| q.name == p.name) {
                return bad(
                    file,
                    &k("name"),
                    format!("phase name `{}` is used twice", p.name),
                );
            }
            positive(file, &k("rho0"), p.rho0)?;
            non_negative(file, &k("mu"), p.mu)?;
            positive(file, &k("eos.p_r"), p.eos.p_r)?;
            positive(file, &k("eos.gamma"), p.eos.gamma)?;
            finite(file, &k("eos.p0"), p.eos.p0)?;
            if !self.blocks.iter().any(|b| b.phase == p.name) {
                return bad(
                    file,
                    &k("name"),
                    format!("phase `{}` is used by no block", p.name),
                );
            }
        }
        Ok(())
    }

    /// That `name` (at `key`) names a phase.
    fn check_phase_name(&self, file: &str, key: &str, name: &str) -> Checked {
        if self.phase_index(name).is_some() {
            return Ok(());
        }
        let names: Vec<_> = self.phases.iter().map(|p| p.name.as_str()).collect();
        bad(
            file,
            key,
            format!("no phase named `{name}` (phases: {})", names.join(", ")),
        )
    }

    fn check_blocks(&self, file: &str) -> Checked {
        if self.blocks.is_empty() {
            return bad(file, "blocks", "at least one block is needed".into());
        }
        for (i, b) in self.blocks.iter().enumerate() {
            let k = |s: &str| format!("blocks[{i}].{s}");
            check_shape(file, &k("shape"), &b.shape)?;
            for (c, s) in b.cut.iter().enumerate() {
                check_shape(file, &k(&format!("cut[{c}]")), s)?;
            }
            for (c, v) in b.velocity.iter().enumerate() {
                finite(file, &k(&format!("velocity[{c}]")), *v)?;
            }
            if let Some(exprs) = &b.velocity_field {
                if b.velocity != [0.0, 0.0] {
                    return bad(
                        file,
                        &k("velocity_field"),
                        "give `velocity` or `velocity_field`, not both".into(),
                    );
                }
                let (lo, hi) = b.shape.bounds();
                let (xm, ym) = (0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]));
                for (c, text) in exprs.iter().enumerate() {
                    let key = k(&format!("velocity_field[{c}]"));
                    let f = super::field::Field::parse(file, &key, text)?;
                    let v = f.at(xm, ym);
                    if !v.is_finite() {
                        return bad(
                            file,
                            &key,
                            format!("`{text}` is {v} at the block's centre ({xm}, {ym})"),
                        );
                    }
                }
            }
            if let Some(text) = &b.pressure_field {
                let key = k("pressure_field");
                let f = super::field::Field::parse(file, &key, text)?;
                let (lo, hi) = b.shape.bounds();
                let (xm, ym) = (0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]));
                let p = f.at(xm, ym);
                if !p.is_finite() {
                    return bad(
                        file,
                        &key,
                        format!("`{text}` is {p} at the block's centre ({xm}, {ym})"),
                    );
                }
            }
            if let Some(sf) = b.hydrostatic_surface {
                finite(file, &k("hydrostatic_surface"), sf)?;
                if self.initial.hydrostatic.is_none() {
                    return bad(
                        file,
                        &k("hydrostatic_surface"),
                        "needs an [initial.hydrostatic] section naming the liquid".into(),
                    );
                }
            }
            self.check_inside_domain(file, &k("shape"), &b.shape)?;
        }
        Ok(())
    }

    fn check_inside_domain(&self, file: &str, key: &str, shape: &Shape) -> Checked {
        let (lo, hi) = shape.bounds();
        let (dlo, dhi) = (self.domain.min, self.domain.max);
        let eps = 1e-9 * (dhi[0] - dlo[0]).max(dhi[1] - dlo[1]);
        if lo[0] < dlo[0] - eps
            || lo[1] < dlo[1] - eps
            || hi[0] > dhi[0] + eps
            || hi[1] > dhi[1] + eps
        {
            return bad(
                file,
                key,
                format!(
                    "extends outside the domain [{}, {}] x [{}, {}]: bounds [{}, {}] x [{}, {}]",
                    dlo[0], dhi[0], dlo[1], dhi[1], lo[0], hi[0], lo[1], hi[1]
                ),
            );
        }
        Ok(())
    }

    fn check_particle_count(&self, file: &str) -> Checked {
        let est = self.estimated_particles();
        if est > MAX_PARTICLES as f64 {
            return bad(
                file,
                "numerics.dx",
                format!(
                    "Δx = {} gives about {:.3e} particles, which would need about {:.1} GiB; the limit is {MAX_PARTICLES}",
                    self.numerics.dx,
                    est,
                    est * BYTES_PER_PARTICLE as f64 / (1u64 << 30) as f64
                ),
            );
        }
        Ok(())
    }

    fn check_time(&self, file: &str) -> Checked {
        let t = &self.time;
        positive(file, "time.end", t.end)?;
        positive(file, "time.output_interval", t.output_interval)?;
        match &t.step {
            StepControl::Fixed { dt } => {
                positive(file, "time.step.dt", *dt)?;
                if *dt > t.end {
                    return bad(
                        file,
                        "time.step.dt",
                        format!("{dt} s is longer than time.end = {} s", t.end),
                    );
                }
            }
            StepControl::Adaptive {
                cfl,
                viscous,
                force,
                max_dt,
                min_dt,
            } => {
                positive(file, "time.step.cfl", *cfl)?;
                positive(file, "time.step.viscous", *viscous)?;
                positive(file, "time.step.force", *force)?;
                positive(file, "time.step.min_dt", *min_dt)?;
                if let Some(m) = max_dt {
                    positive(file, "time.step.max_dt", *m)?;
                }
                if *cfl > 1.0 {
                    return bad(
                        file,
                        "time.step.cfl",
                        format!("must be at most 1, got {cfl}"),
                    );
                }
            }
        }
        Ok(())
    }

    fn check_physics(&self, file: &str) -> Checked {
        for (c, g) in self.physics.gravity.iter().enumerate() {
            finite(file, &format!("physics.gravity[{c}]"), *g)?;
        }
        if let Some(b) = &self.physics.explicit_buoyancy {
            if self.phase_index(&b.liquid).is_none() {
                return bad(
                    file,
                    "physics.explicit_buoyancy.liquid",
                    format!("no phase named `{}`", b.liquid),
                );
            }
        }
        let key = "physics.surface_tension";
        match &self.physics.surface_tension {
            None => Ok(()),
            Some(SurfaceTension::Zhang2022(p)) => p.validate(file, key),
            Some(st @ (SurfaceTension::Morris2000(p) | SurfaceTension::Adami2010(p))) => {
                p.validate(file, key, st.name(), self.numerics.kernel)
            }
        }
    }

    fn check_initial(&self, file: &str) -> Checked {
        if let Some(h) = &self.initial.hydrostatic {
            if self.phase_index(&h.phase).is_none() {
                return bad(
                    file,
                    "initial.hydrostatic.phase",
                    format!("no phase named `{}`", h.phase),
                );
            }
            finite(file, "initial.hydrostatic.surface", h.surface)?;
        }
        if let Some(p) = &self.initial.projection {
            let key = "initial.projection";
            if !(p.cell.is_finite() && p.cell >= 1.0) {
                return bad(
                    file,
                    &format!("{key}.cell"),
                    format!("must be at least 1 (a grid spacing in Δx), got {}", p.cell),
                );
            }
            if !(1..=20).contains(&p.passes) {
                return bad(
                    file,
                    &format!("{key}.passes"),
                    format!("must be 1 to 20, got {}", p.passes),
                );
            }
            if !self.boundaries.periodic.is_empty() {
                return bad(file, key, "is not available with boundaries.periodic (the grid has walls or a free surface at every side)".into());
            }
        }
        Ok(())
    }
}

fn bad(file: &str, key: &str, problem: String) -> Checked {
    Err(CaseError::invalid(file, key, problem))
}

fn check_shape(file: &str, key: &str, s: &Shape) -> Checked {
    match s {
        Shape::Rectangle { min, max } => {
            for k in 0..2 {
                finite(file, &format!("{key}.min[{k}]"), min[k])?;
                finite(file, &format!("{key}.max[{k}]"), max[k])?;
                if max[k] <= min[k] {
                    return bad(
                        file,
                        &format!("{key}.max[{k}]"),
                        format!("must be greater than min[{k}] = {}, got {}", min[k], max[k]),
                    );
                }
            }
        }
        Shape::Circle { center, radius } => {
            finite(file, &format!("{key}.center[0]"), center[0])?;
            finite(file, &format!("{key}.center[1]"), center[1])?;
            positive(file, &format!("{key}.radius"), *radius)?;
        }
        Shape::Ellipse { center, semi_axes } => {
            finite(file, &format!("{key}.center[0]"), center[0])?;
            finite(file, &format!("{key}.center[1]"), center[1])?;
            positive(file, &format!("{key}.semi_axes[0]"), semi_axes[0])?;
            positive(file, &format!("{key}.semi_axes[1]"), semi_axes[1])?;
        }
    }
    Ok(())
}
