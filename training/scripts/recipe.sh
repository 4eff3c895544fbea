# The shipped recipe, shared by train_shipped.sh, loso.sh and loo.sh (sourced, not run).
# Defined by steps and seeds (torch/numpy seed 0, simulator seeds from data.seed 0), not by minutes.
#
# Architecture and augmentation (issue 8): per-cell convolutional detector head, residual tracker, gait from
# the legs' relative position; shifts over the whole box, +-5 deg rotations, +-10 % scale, point dropout
# up to 20 %, the authors' crop on 30 % of the frames, 1 cm quantisation of simulated x, label offset 0.025 m.
# Gait windows: the legs' separation scaled by 0.7-1.3 per axis (gait_geometry=0.3: other patients' step
# length and width; +6.6 points of LOSO gait accuracy, training/scripts/loso_gait.sh).
RECIPE=(cnn.head=conv cnn.out_activation=none tracker.residual=true gait.inputs=relative
    data.shift_mode=box data.shift_p=0.8 data.rotate_deg=5 data.scale=0.1 data.dropout_max=0.2
    data.crop_p=0.3 data.quantise_x=0.01 data.centre_offset=0.025 data.synthetic_val_frames=1000)
# 1. synthetic-only CNN pretraining (sees no real recording, so every fold can start from it)
PRETRAIN=(stages=cnn data.real= train_cnn.lr=1e-3 train_cnn.max_steps=1600 train_cnn.eval_every=200)
# 2. real recordings + synthetic walks, cnn -> tracker -> gait (add data.real=... init_cnn=...)
STAGED=(train_cnn.lr=5e-4 train_cnn.max_steps=1300 train_cnn.eval_every=300 train_tracker.max_steps=1500
    train_gait.max_steps=6000 tracker_variants=3 select_cnn=mean select=mean gait_geometry=0.3)
