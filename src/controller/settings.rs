//! The settings every controller of the six methods has, written once for the two configurations: the
//! paper's two-link [`super::TwoLinkControllerConfig`] and the n-joint [`super::ArmControllerConfig`]. Each is a
//! flat TOML table (`[controller]`), refusing unknown keys; serde's `flatten` would refuse
//! `deny_unknown_fields`, so the shared fields are spliced into each struct by [`controller_config!`]
//! rather than nested in one, and [`copy_shared_settings!`] builds one configuration from the other.

/// A controller configuration: the shared settings in their places, the kind's surface gains `c` and
/// reference types, and its own fields after `trial_length` and before `disturbance`.
macro_rules! controller_config {
    (
        $(#[$attr:meta])*
        pub struct $name:ident {
            $(#[$c_attr:meta])* c: $c:ty,
            $(#[$r_attr:meta])* reference: $r:ty,
            after_trial_length { $($(#[$a_attr:meta])* $a_field:ident: $a_ty:ty,)* }
            before_disturbance { $($(#[$b_attr:meta])* $b_field:ident: $b_ty:ty,)* }
        }
    ) => {
        $(#[$attr])*
        #[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
        #[serde(deny_unknown_fields, default)]
        pub struct $name {
            /// Which of the six methods.
            pub method: $crate::controller::Method,
            /// Controller sample time dt \[s\] (1e-3).
            pub sample_time: f64,
            $(#[$c_attr])*
            pub c: $c,
            /// λ of the exponential reaching law (0.5).
            pub lambda: f64,
            /// k of the reaching laws (50).
            pub k: f64,
            /// Fractional order β, 0 < β < 1 (0.7).
            pub beta: f64,
            /// γ of the robust term γ sign(s) of the RBF variants [N·m] (0.5).
            pub gamma: f64,
            /// Γ of the adaptive law (eq. 14) (500).
            pub adaptation_gain: f64,
            /// Width b_j of the Gaussians (10).
            pub rbf_width: f64,
            /// Scalar centres c_j, each used for (e, ė) ({-1.5, -1, ..., 1.5}).
            pub rbf_centres: Vec<f64>,
            /// Learning gain L [1/s] (10).
            pub learning_gain: f64,
            /// Trial length T \[s\] (5); 0 = one endless trial, no learning.
            pub trial_length: f64,
            $($(#[$a_attr])* pub $a_field: $a_ty,)*
            $(#[$r_attr])*
            pub reference: $r,
            /// How the fractional operators are evaluated.
            pub fractional: $crate::fractional::FractionalConfig,
            /// Boundary layer φ: sign(s) → sat(s/φ) when φ > 0 (0: pure sign, as in the paper).
            pub boundary_layer: f64,
            /// Keep the RBF weights from one trial to the next (default: restart at 0).
            pub keep_weights: bool,
            /// Add the known disturbance F(t) to every joint's torque, as the paper's eq. (13) writes
            /// (default off: it would cancel the disturbance exactly and leave the network nothing to
            /// learn).
            pub disturbance_feedforward: bool,
            $($(#[$b_attr])* pub $b_field: $b_ty,)*
            /// The disturbance model, used only with `disturbance_feedforward`.
            pub disturbance: $crate::plant::Disturbance,
        }
    };
}

/// `$ty { shared settings of $from, $($field: $value),* }`: a configuration of one kind from one of the
/// other, the kind's own fields given.
macro_rules! copy_shared_settings {
    ($from:expr, $ty:ident { $($field:ident: $value:expr),* $(,)? }) => {{
        let f = $from;
        $ty {
            method: f.method,
            sample_time: f.sample_time,
            lambda: f.lambda,
            k: f.k,
            beta: f.beta,
            gamma: f.gamma,
            adaptation_gain: f.adaptation_gain,
            rbf_width: f.rbf_width,
            rbf_centres: f.rbf_centres.clone(),
            learning_gain: f.learning_gain,
            trial_length: f.trial_length,
            fractional: f.fractional,
            boundary_layer: f.boundary_layer,
            keep_weights: f.keep_weights,
            disturbance_feedforward: f.disturbance_feedforward,
            disturbance: f.disturbance,
            $($field: $value),*
        }
    }};
}
