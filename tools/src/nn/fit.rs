//! The fit: runs `tools/nn/train.py` (scikit-learn) on the demonstration files and turns its JSON
//! into a checked policy file.

use cyb_core::control::mlp::Activation;
use cyb_core::control::outer::nn::features::{FEATURES, OUTPUTS};
use cyb_core::control::outer::nn::{HIDDEN1, HIDDEN2, MAX_FILE_BYTES, NnPolicy, PolicyHeader, Prior};
use serde::Deserialize;
use std::path::Path;
use std::process::Command;

/// What train.py prints.
#[derive(Debug, Deserialize)]
pub struct FitOutput {
    /// Subtracted from each feature.
    pub input_offset: Vec<f32>,
    /// Multiplied into it.
    pub input_scale: Vec<f32>,
    /// Added to each output.
    pub output_offset: Vec<f32>,
    /// Multiplying it first.
    pub output_scale: Vec<f32>,
    /// `tanh` or `relu`.
    pub activation: String,
    /// Three layers.
    pub layers: Vec<FitLayer>,
    /// Rows fitted.
    pub train_rows: usize,
    /// Rows held out.
    pub val_rows: usize,
    /// Epochs run.
    pub epochs: usize,
    /// Mean squared error of the normalised outputs on the training rows.
    pub train_loss: f64,
    /// The same on the validation rows.
    pub val_loss: f64,
    /// RMS label error on the validation rows, per output, in physical units.
    pub val_rms_per_output: Vec<f64>,
    /// Seconds the fit took.
    pub fit_seconds: f64,
    /// Versions, for the record.
    pub sklearn_version: String,
    /// Versions, for the record.
    pub numpy_version: String,
}

/// One dense layer as train.py prints it (`weights[o][i]`).
#[derive(Debug, Deserialize)]
pub struct FitLayer {
    /// Rows of the weight matrix.
    pub weights: Vec<Vec<f32>>,
    /// Biases.
    pub bias: Vec<f32>,
}

/// Runs the fit.
pub fn run(
    python: &Path,
    script: &Path,
    train: &Path,
    val: &Path,
    epochs: usize,
    seed: u64,
) -> Result<FitOutput, String> {
    let out = Command::new(python)
        .arg(script)
        .args(["--train".as_ref(), train.as_os_str(), "--val".as_ref(), val.as_os_str()])
        .args(["--features", &FEATURES.to_string(), "--outputs", &OUTPUTS.to_string()])
        .args(["--hidden", &HIDDEN1.to_string(), &HIDDEN2.to_string()])
        .args(["--epochs", &epochs.to_string(), "--seed", &seed.to_string()])
        .output()
        .map_err(|e| format!("cannot run {}: {e}", python.display()))?;
    if !out.status.success() {
        return Err(format!(
            "{} failed ({}): {}",
            script.display(),
            out.status,
            String::from_utf8_lossy(&out.stderr).trim()
        ));
    }
    serde_json::from_slice(&out.stdout).map_err(|e| format!("{}: its output: {e}", script.display()))
}

/// The policy file for a fit; `Err` says which part of the fit's output does not fit the network.
pub fn policy_bytes(
    fit: &FitOutput,
    prior: Prior,
    max_position_error_m: f32,
    seed: u64,
) -> Result<Vec<u8>, String> {
    let activation = match fit.activation.as_str() {
        "tanh" => Activation::Tanh,
        "relu" => Activation::Relu,
        other => return Err(format!("activation '{other}': tanh or relu")),
    };
    let mut p = NnPolicy::zeros(PolicyHeader::for_policy_net(activation, prior, max_position_error_m, seed));
    copy("input_offset", &fit.input_offset, &mut p.input_offset)?;
    copy("input_scale", &fit.input_scale, &mut p.input_scale)?;
    copy("output_offset", &fit.output_offset, &mut p.output_offset)?;
    copy("output_scale", &fit.output_scale, &mut p.output_scale)?;
    let [l1, l2, l3] = &fit.layers[..] else {
        return Err(format!("{} layers, 3 expected", fit.layers.len()));
    };
    copy_layer("hidden1", l1, p.net.hidden1.weights.as_flattened_mut(), &mut p.net.hidden1.bias)?;
    copy_layer("hidden2", l2, p.net.hidden2.weights.as_flattened_mut(), &mut p.net.hidden2.bias)?;
    copy_layer("output", l3, p.net.output.weights.as_flattened_mut(), &mut p.net.output.bias)?;
    let mut buf = vec![0u8; MAX_FILE_BYTES];
    let n = p.encode(&mut buf).map_err(|e| e.to_string())?;
    buf.truncate(n);
    // What the firmware will do with it: parse it back, so a bad fit fails here and not in flight.
    NnPolicy::parse(&buf).map_err(|e| format!("the written policy does not parse: {e}"))?;
    Ok(buf)
}

fn copy(name: &str, src: &[f32], dst: &mut [f32]) -> Result<(), String> {
    if src.len() != dst.len() {
        return Err(format!("{name}: {} values, {} expected", src.len(), dst.len()));
    }
    dst.copy_from_slice(src);
    Ok(())
}

fn copy_layer(name: &str, l: &FitLayer, w: &mut [f32], b: &mut [f32]) -> Result<(), String> {
    let flat: Vec<f32> = l.weights.iter().flatten().copied().collect();
    if l.weights.len() != b.len() {
        return Err(format!("{name}: {} weight rows, {} expected", l.weights.len(), b.len()));
    }
    copy(&format!("{name}.weights"), &flat, w)?;
    copy(&format!("{name}.bias"), &l.bias, b)
}
