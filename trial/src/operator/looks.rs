//! What the operator reads at a look: with the error model (operator v2) draws around the
//! truth, with the console's views (operator v3) the offset located from the views' readings
//! (`vision.rs`, `locate.rs`), and what the descent's looks decide; the socket's height as the
//! looks have given it.

use nalgebra::{Vector2, Vector3};
use rand_distr::{Distribution, Normal};

use vfbench_controller::manifold::{Pose, Quat};

use super::locate::{locate, Gaussian3};
use super::vision::{plug_corners_ee, socket_corners_insertion, Reading, ViewGeometry};
use super::*;

/// What one look through the views gave: the hand's pose when the image was taken, and the
/// offset plug − socket (m, world) with its covariance.
pub(super) struct RelativeLook {
    pub(super) hand: Pose,
    pub(super) offset_m: Vector3<f64>,
    pub(super) cov_m2: nalgebra::Matrix3<f64>,
}

/// The readings of one view (at most 8 corners per object and view), without allocating.
pub(super) fn of_view(readings: &[Reading], view: usize) -> ([Reading; 16], usize) {
    let mut out = [Reading { view: 0, corner: 0, uv_px: Vector2::zeros() }; 16];
    let mut n = 0;
    for r in readings.iter().filter(|r| r.view == view) {
        if n < out.len() {
            out[n] = *r;
            n += 1;
        }
    }
    (out, n)
}

/// The larger lateral SD of a position covariance (m): √max(σ_x², σ_y²).
pub(super) fn lateral_sd_m(cov: &nalgebra::Matrix3<f64>) -> f64 {
    cov[(0, 0)].max(cov[(1, 1)]).max(0.0).sqrt()
}

impl Operator {
    pub(super) fn gaussian2(&mut self, sd: f64) -> Vector2<f64> {
        match Normal::new(0.0, sd) {
            Ok(n) => Vector2::new(n.sample(&mut self.rng), n.sample(&mut self.rng)),
            Err(_) => Vector2::zeros(),
        }
    }

    /// The perception of the target's yaw in one look at `height_m`: updates the perceived
    /// rotation (the precision-weighted mean of every look's error since the target was chosen).
    pub(super) fn look_yaw(&mut self, truth: &Pose, height_m: f64) -> Quat {
        let sd = self.participant.perception_yaw_floor_rad + 0.05 * height_m.max(0.0);
        let e = Normal::new(0.0, sd).map(|n| n.sample(&mut self.rng)).unwrap_or(0.0);
        let w = 1.0 / (sd * sd);
        self.yaw_evidence.0 += e * w;
        self.yaw_evidence.1 += w;
        let yaw = self.yaw_evidence.0 / self.yaw_evidence.1;
        Quat::from_axis_angle(&Vector3::z(), yaw) * truth.rotation
    }

    /// A look from afar: the target's position with σ(height), its yaw.
    pub(super) fn look_at_target(&mut self, t: f64, truth: &Pose, height_m: f64) -> f64 {
        let sd = self.participant.look_sd_m(height_m, 0.0);
        let e = self.gaussian2(sd);
        let rotation = self.look_yaw(truth, height_m);
        self.perceived_target = Pose::new(truth.position + lateral(e), rotation);
        self.work.looks += 1;
        self.last_look_s = Some(t);
        sd
    }

    /// A close look: the offset of the (delayed) plug from the socket, with σ growing with the
    /// height and the offset, and the socket's depth and yaw. Returns the measured offset and
    /// the σ the person knows their look has (computed from what they measured).
    pub(super) fn look_at_offset(&mut self, t: f64, truth: &Pose, seen: &Pose, height_m: f64) -> (Vector2<f64>, f64) {
        let offset = (seen.position - truth.position).xy();
        let e = self.gaussian2(self.participant.look_sd_m(height_m, offset.norm()));
        let measured = offset + e;
        self.perceived_target.rotation = self.look_yaw(truth, height_m);
        // The depth is seen exactly: the plug's height over the board is not what limits a
        // person here (assumption).
        self.perceived_target.position.z = truth.position.z;
        self.work.looks += 1;
        self.last_look_s = Some(t);
        (measured, self.participant.look_sd_m(height_m, measured.norm()))
    }

    /// One look through the views: in each view on its own, the plug (around where the hand put
    /// it) and the socket (around `socket_prior`) located from that view's readings, and their
    /// offset plug − socket; the views' offsets fused by their information. Judged within one
    /// view, a misjudged direction of that view moves both objects alike and leaves their offset
    /// wrong only by their depth difference times its tangent. A view that does not show both
    /// objects says nothing.
    pub(super) fn look_relative(&mut self, t: f64, geometry: &ViewGeometry, eyes: &mut dyn Eyes, socket_prior: &Gaussian3) -> RelativeLook {
        let delay = self.image_age_s();
        let hand = self.seen_at(t - delay).unwrap_or(self.perceived_target);
        let look = eyes.look(delay);
        let views = geometry.views(&to_isometry(&hand));
        let sd = geometry.reading_sd_px();
        let plug_shape = plug_corners_ee().map(|d| hand.rotation.rotate(&d));
        let socket_shape = socket_corners_insertion().map(|d| self.perceived_target.rotation.rotate(&d));
        let plug_prior = Gaussian3::isotropic(hand.position, HAND_PRIOR_SD_M);
        let (mut information, mut weighted) = (nalgebra::Matrix3::zeros(), Vector3::zeros());
        for v in 0..views.len() {
            let (plug_readings, n_plug) = of_view(look.plug, v);
            let (socket_readings, n_socket) = of_view(look.socket, v);
            // An offset is judged within an image: a view that shows only one of the two says
            // nothing of it (its absolute place would carry the whole misjudged direction).
            if n_plug == 0 || n_socket == 0 {
                continue;
            }
            let plug = locate(&views, &plug_shape, &plug_readings[..n_plug], &sd, &plug_prior);
            let socket = locate(&views, &socket_shape, &socket_readings[..n_socket], &sd, socket_prior);
            let perspective =
                vision::perspective_cov_m2(&(plug.mean_m - socket.mean_m), geometry.viewer.view_direction_sd_deg.to_radians());
            if let Some(w) = (plug.cov_m2 + socket.cov_m2 + perspective).try_inverse() {
                information += w;
                weighted += w * (plug.mean_m - socket.mean_m);
            }
        }
        self.work.looks += 1;
        self.last_look_s = Some(t);
        // No view showed either object: the priors' offset. (With two views the priors count
        // twice; against readings they weigh little.)
        let prior = (hand.position - socket_prior.mean_m, plug_prior.cov_m2 + socket_prior.cov_m2);
        let (offset, cov) = match information.try_inverse() {
            Some(cov) if information.norm() > 0.0 => (cov * weighted, cov),
            _ => prior,
        };
        RelativeLook { hand, offset_m: offset, cov_m2: cov }
    }

    /// A far look through the views ([`PerceptionMode::ConsoleViews`]): the socket where the
    /// look puts it against the plug, around the layout's pose. Returns the lateral SD.
    pub(super) fn look_at_target_views(&mut self, t: f64, geometry: &ViewGeometry, eyes: &mut dyn Eyes, board_z_m: f64) -> f64 {
        let layout = self.target_layout;
        let height = self.hand_height_then(t, board_z_m);
        self.perceived_target = Pose::new(layout.position, self.look_yaw(&layout, height));
        let look = self.look_relative(t, geometry, eyes, &Gaussian3::isotropic(layout.position, LAYOUT_PRIOR_SD_M));
        let socket = look.hand.position - look.offset_m;
        self.socket_z_evidence = (0.0, 0.0);
        self.add_socket_z(socket.z, look.cov_m2[(2, 2)]);
        self.perceived_target.position = Vector3::new(socket.x, socket.y, self.socket_z());
        lateral_sd_m(&look.cov_m2)
    }

    /// A close look through the views: the lateral offset of the plug from the socket and its
    /// SD, and the socket's height from the plug's. A hidden object leaves its prior, so a look
    /// that sees no socket says little.
    pub(super) fn look_at_offset_views(
        &mut self,
        t: f64,
        geometry: &ViewGeometry,
        eyes: &mut dyn Eyes,
        board_z_m: f64,
    ) -> (Vector2<f64>, f64) {
        let layout = self.target_layout;
        let height = self.hand_height_then(t, board_z_m);
        self.perceived_target.rotation = self.look_yaw(&layout, height);
        let prior = Gaussian3::isotropic(self.perceived_target.position, SOCKET_LOOK_PRIOR_SD_M);
        let look = self.look_relative(t, geometry, eyes, &prior);
        self.add_socket_z(look.hand.position.z - look.offset_m.z, look.cov_m2[(2, 2)]);
        self.perceived_target.position.z = self.socket_z();
        (look.offset_m.xy(), lateral_sd_m(&look.cov_m2))
    }

    /// While inserting through the views: a look per fixation, each giving the plug's height
    /// (the socket's believed height plus the plug's height over it); returns the latest and the
    /// one about 0.3 s before it.
    pub(super) fn watch_descent(&mut self, t: f64, geometry: &ViewGeometry, eyes: &mut dyn Eyes) -> Option<(f64, f64)> {
        // The look that started the insertion was just taken: the first on the way down comes a
        // look's time later, and until then there is nothing to judge the descent by.
        if t >= self.next_insert_look_s {
            let prior = Gaussian3::isotropic(self.perceived_target.position, SOCKET_LOOK_PRIOR_SD_M);
            let look = self.look_relative(t, geometry, eyes, &prior);
            self.correct_descent(t, &look);
            self.insert_heights.push_back((t, self.perceived_target.position.z + look.offset_m.z));
            while self.insert_heights.len() > 8 {
                self.insert_heights.pop_front();
            }
            self.next_insert_look_s = t + self.look_s();
        }
        let (t_last, z_last) = self.insert_heights.back().copied()?;
        let before = self.insert_heights.iter().rev().find(|(ti, _)| *ti <= t_last - 0.3).or(self.insert_heights.front());
        Some((z_last, before.map_or(z_last, |(_, z)| *z)))
    }

    /// A correction while going down, above the socket's rim: a look that shows the plug off the
    /// socket by more than the person's uncertainty about it (and their tremor) moves the rest of the descent
    /// across by −offset, with the motor noise of a sub-movement of that amplitude. As the plug
    /// nears the socket, the misjudged perspective matters less ([`vision::perspective_cov_m2`]), so
    /// what was not seen from 15 mm above is seen at the rim. A look that shows only one of the
    /// two (the plug inside the cavity, hidden by the housing) leaves the priors' wide offset
    /// and corrects nothing.
    ///
    /// Between corrections the person moves and waits (Ferrell 1965): a correction's result is
    /// judged only in an image taken after it ended, so the next one waits for its movement
    /// time plus the image's age. An offset beyond [`DESCENT_CORRECTION_MAX_M`] is not corrected
    /// on the way down: the person stops and aligns afresh where the plug is.
    pub(super) fn correct_descent(&mut self, t: f64, look: &RelativeLook) {
        let offset = look.offset_m.xy();
        let sd = lateral_sd_m(&look.cov_m2);
        let Some(plan) = self.plan else { return };
        // At the rim and below it the socket's chamfer and walls guide the plug; a lateral push
        // there only wedges it against a wall (seen in the study's first run: a plug 0.1 mm off
        // the axis, 2.4 mm deep, pushed sideways by 0.6 mm and held, every attempt a jam).
        let at_the_rim = look.offset_m.z < vfbench_sim::models::cubesat::CAVITY_DEPTH_M + 0.002;
        if at_the_rim
            || t < self.next_descent_correction_s
            || offset.norm() <= (2.0 * self.participant.tremor_rms_m).max(sd)
            || plan.done(t)
        {
            return;
        }
        let amplitude = offset.norm();
        if amplitude > DESCENT_CORRECTION_MAX_M {
            let here = plan.at(t);
            self.plan = Some(MinJerk { from: here, to: here, t0: t, duration: self.look_s() });
            self.begin_alignment(t, AFTER_JAM_SD_M);
            log::debug!(target: crate::TRACE_TARGET, "t {t:6.2} descending: the plug seen {:.2} mm off the socket, stops to align", amplitude * 1e3);
            return;
        }
        let error = self.gaussian2(self.participant.motor_noise_fraction * amplitude);
        let shift = lateral(error - offset);
        let remaining_s = plan.t0 + plan.duration - t;
        let movement_s = self.participant.movement_time_s(amplitude, 2.0 * AIM_TOLERANCE_M);
        let duration = remaining_s.max(movement_s);
        self.plan = Some(MinJerk { from: plan.at(t), to: Pose::new(plan.to.position + shift, plan.to.rotation), t0: t, duration });
        self.next_descent_correction_s = t + movement_s + self.image_age_s();
        self.work.submovements += 1;
        log::debug!(
            target: crate::TRACE_TARGET,
            "t {t:6.2} descending: the plug seen [{:5.2} {:5.2}] ± {:.2} mm off the socket, corrected",
            offset.x * 1e3,
            offset.y * 1e3,
            sd * 1e3
        );
    }

    /// How high above the board the hand held the plug when the image now seen was taken.
    pub(super) fn hand_height_then(&self, t: f64, board_z_m: f64) -> f64 {
        self.seen_at(t - self.image_age_s()).map_or(0.0, |h| h.position.z - board_z_m)
    }

    /// Adds one look's estimate of the socket's height (m, with its variance) to the evidence.
    pub(super) fn add_socket_z(&mut self, z_m: f64, var_m2: f64) {
        if var_m2.is_finite() && var_m2 > 0.0 && z_m.is_finite() {
            self.socket_z_evidence.0 += z_m / var_m2;
            self.socket_z_evidence.1 += 1.0 / var_m2;
        }
    }

    /// The socket's height as the looks give it (the layout's before any).
    pub(super) fn socket_z(&self) -> f64 {
        if self.socket_z_evidence.1 > 0.0 {
            self.socket_z_evidence.0 / self.socket_z_evidence.1
        } else {
            self.target_layout.position.z
        }
    }
}
