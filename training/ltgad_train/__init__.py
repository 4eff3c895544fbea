"""Training, evaluation and ONNX export of the ltgad leg-tracking and gait networks.

Modules: `config` (dataclass configs), `model` (networks, checkpoints), `losses`, `data` (segments and
augmentation through the `ltgad` binding), `train` (staged, time-budgeted training), `loo`
(leave-one-recording-out), `evaluate` / `metrics` / `plots`, `export` (ONNX + model spec).
Command line: ``python -m ltgad_train {train,loo,evaluate,export}``.
"""
