# The numbers the thesis publishes (chapter 5 of "Development of a controller for robotic
# manipulation through learning from demonstration", Politecnico di Torino; its text is the
# project's seed), each with the table or section it is from. Read by `drake-lfd thesis`
# (drake_lfd/analysis/thesis_comparison.py), which prints our preset's numbers beside these.
#
# Transcription notes (the text is an OCR of the PDF):
# - Tables 5.1 and 5.2 leave the Gaussians cell blank in the first row of each force-components
#   block: 1 Gaussian (the blocks run 1, 2, 3).
# - Tables 5.3 and 5.4 lose the first three Gaussian counts; they are 5, 10 and 15 (the rows run
#   up to 20 and 30, and the text names 15 as the best).
# - Table 5.2, 6 components x 3 Gaussians: the accuracy is unreadable ("θ ."): null.
# - Table 5.4, 5 Gaussians: the position RMSE is printed 0.0074 next to an MSE of 0.0055, whose
#   root is 0.074; kept as printed.
# - Orientation is in Euler angles throughout; all errors are in normalized units (max-abs
#   scaling, METHOD.md step 8). The "variance" is eq. 5.7, the variance of the predictions.
hmm:
  - {table: "5.1", split: train, force_components: 2, gaussians: 1, accuracy: 0.943, precision: 0.95, recall: 0.92, f1: 0.94}
  - {table: "5.1", split: train, force_components: 2, gaussians: 2, accuracy: 0.95, precision: 0.96, recall: 0.937, f1: 0.943}
  - {table: "5.1", split: train, force_components: 2, gaussians: 3, accuracy: 0.95, precision: 0.96, recall: 0.912, f1: 0.93}
  - {table: "5.1", split: train, force_components: 3, gaussians: 1, accuracy: 0.939, precision: 0.959, recall: 0.919, f1: 0.9331}
  - {table: "5.1", split: train, force_components: 3, gaussians: 2, accuracy: 0.945, precision: 0.96, recall: 0.925, f1: 0.937}
  - {table: "5.1", split: train, force_components: 3, gaussians: 3, accuracy: 0.94, precision: 0.945, recall: 0.946, f1: 0.942}
  - {table: "5.1", split: train, force_components: 6, gaussians: 1, accuracy: 0.854, precision: 0.863, recall: 0.84, f1: 0.851}
  - {table: "5.1", split: train, force_components: 6, gaussians: 2, accuracy: 0.88, precision: 0.89, recall: 0.885, f1: 0.87}
  - {table: "5.1", split: train, force_components: 6, gaussians: 3, accuracy: 0.876, precision: 0.865, recall: 0.832, f1: 0.85}
  - {table: "5.2", split: test, force_components: 2, gaussians: 1, accuracy: 0.96, precision: 0.967, recall: 0.94, f1: 0.95}
  - {table: "5.2", split: test, force_components: 2, gaussians: 2, accuracy: 0.965, precision: 0.966, recall: 0.97, f1: 0.961}
  - {table: "5.2", split: test, force_components: 2, gaussians: 3, accuracy: 0.94, precision: 0.95, recall: 0.96, f1: 0.95}
  - {table: "5.2", split: test, force_components: 3, gaussians: 1, accuracy: 0.952, precision: 0.966, recall: 0.9345, f1: 0.947}
  - {table: "5.2", split: test, force_components: 3, gaussians: 2, accuracy: 0.957, precision: 0.975, recall: 0.935, f1: 0.952}
  - {table: "5.2", split: test, force_components: 3, gaussians: 3, accuracy: 0.95, precision: 0.93, recall: 0.97, f1: 0.95}
  - {table: "5.2", split: test, force_components: 6, gaussians: 1, accuracy: 0.854, precision: 0.862, recall: 0.841, f1: 0.856}
  - {table: "5.2", split: test, force_components: 6, gaussians: 2, accuracy: 0.915, precision: 0.89, recall: 0.92, f1: 0.89}
  - {table: "5.2", split: test, force_components: 6, gaussians: 3, accuracy: null, precision: 0.88, recall: 0.864, f1: 0.873}
gmr:
  - {table: "5.3", split: train, gaussians: 5, position_mse: 0.0044, position_rmse: 0.069, position_variance: 0.47, orientation_mse: 0.0085, orientation_rmse: 0.095, orientation_variance: 0.48}
  - {table: "5.3", split: train, gaussians: 10, position_mse: 0.004, position_rmse: 0.062, position_variance: 0.53, orientation_mse: 0.0081, orientation_rmse: 0.089, orientation_variance: 0.565}
  - {table: "5.3", split: train, gaussians: 15, position_mse: 0.0039, position_rmse: 0.059, position_variance: 0.56, orientation_mse: 0.0072, orientation_rmse: 0.082, orientation_variance: 0.6}
  - {table: "5.3", split: train, gaussians: 20, position_mse: 0.0042, position_rmse: 0.063, position_variance: 0.55, orientation_mse: 0.0076, orientation_rmse: 0.086, orientation_variance: 0.58}
  - {table: "5.3", split: train, gaussians: 30, position_mse: 0.0045, position_rmse: 0.067, position_variance: 0.52, orientation_mse: 0.0083, orientation_rmse: 0.091, orientation_variance: 0.57}
  - {table: "5.4", split: test, gaussians: 5, position_mse: 0.0055, position_rmse: 0.0074, position_variance: 0.32, orientation_mse: 0.027, orientation_rmse: 0.17, orientation_variance: 0.38}
  - {table: "5.4", split: test, gaussians: 10, position_mse: 0.0046, position_rmse: 0.068, position_variance: 0.395, orientation_mse: 0.024, orientation_rmse: 0.16, orientation_variance: 0.48}
  - {table: "5.4", split: test, gaussians: 15, position_mse: 0.0042, position_rmse: 0.065, position_variance: 0.45, orientation_mse: 0.02, orientation_rmse: 0.15, orientation_variance: 0.51}
  - {table: "5.4", split: test, gaussians: 20, position_mse: 0.0048, position_rmse: 0.071, position_variance: 0.39, orientation_mse: 0.023, orientation_rmse: 0.158, orientation_variance: 0.49}
  - {table: "5.4", split: test, gaussians: 30, position_mse: 0.0053, position_rmse: 0.072, position_variance: 0.38, orientation_mse: 0.025, orientation_rmse: 0.16, orientation_variance: 0.48}
integrated:
  - {table: "5.4.1", split: train, position_mse: 0.00452, position_rmse: 0.0673, position_variance: 0.47, orientation_mse: 0.0076, orientation_rmse: 0.0873, orientation_variance: 0.6}
  - {table: "5.4.2", split: test, position_mse: 0.0049, position_rmse: 0.07, position_variance: 0.42, orientation_mse: 0.0248, orientation_rmse: 0.157, orientation_variance: 0.48}
