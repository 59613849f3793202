"""The open peers of `jointlab bench accuracy --peers`, run on one trial.

    .venv-peers/bin/python bench/peers/peers.py IN.csv OUT.csv

IN.csv (written by `jointlab bench accuracy --peers`): the hand's samples on
the contract's time base and the forearm's resampled onto them, in SI units:
    time_s,hgx,hgy,hgz,hax,hay,haz,fgx,fgy,fgz,fax,fay,faz

OUT.csv: per sample, for each peer, the forearm and hand orientations (w x y
z, sensor to a common earth frame) that the peer estimates; jointlab forms
the relative rotation and decomposes it as contracts.md section 3 says, so
every method is scored the same way. Peers:

- `vqf`: the VQF reference (6D) per sensor, headings left as they are;
- `vqf+qmt-heading`: the same, with qmt's heading correction for a 2-DoF
  joint (flexion about the forearm's y axis, deviation about the hand's z);
- `vqf+qmt-axis`: VQF, then qmt's hinge joint-axis estimation (Olsson et
  al. 2020) in place of the known mounting: written as the angle about the
  estimated axis (`axis_angle_deg`), its sign and offset undetermined.
"""

import contextlib
import sys

import numpy as np
import qmt
from vqf import VQF

PEERS = ["vqf", "vqf+qmt-heading"]


def vqf_quats(gyr, acc, ts):
    return VQF(ts).updateBatch(np.ascontiguousarray(gyr), np.ascontiguousarray(acc))["quat6D"]


def main():
    data = np.loadtxt(sys.argv[1], delimiter=",", skiprows=1, ndmin=2)
    t = data[:, 0]
    # The median step's rate to the nearest 5 Hz: qmt's heading correction
    # needs a rate its own 5 Hz data rate divides (a 90 Hz sensor's whole-ms
    # steps are 11 and 12 ms, whose median reads 91 Hz; 125 Hz reads 124.99).
    ts = 1.0 / (5.0 * round(1.0 / float(np.median(np.diff(t))) / 5.0))
    hand_gyr, hand_acc = data[:, 1:4], data[:, 4:7]
    forearm_gyr, forearm_acc = data[:, 7:10], data[:, 10:13]
    q_hand = vqf_quats(hand_gyr, hand_acc, ts)
    q_forearm = vqf_quats(forearm_gyr, forearm_acc, ts)

    # Segment 1 is the forearm, segment 2 the hand: the first axis is the
    # forearm's y (flexion), the second the hand's z (deviation).
    joint = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    t_uniform = np.arange(len(t)) * ts
    # qmt reports its iterations on standard output, which is the table's:
    # they go to standard error.
    with contextlib.redirect_stdout(sys.stderr):
        q_hand_corrected = qmt.headingCorrection(forearm_gyr, hand_gyr, q_forearm, q_hand, t_uniform, joint, None)[0]
        jhat1, jhat2 = qmt.jointAxisEstHingeOlsson(forearm_acc, hand_acc, forearm_gyr, hand_gyr)[:2]
    j1 = np.asarray(jhat1).reshape(3)
    q_rel = qmt.qmult(qmt.qinv(q_forearm), q_hand_corrected)
    axis_angle = np.rad2deg(np.unwrap(qmt.quatProject(q_rel, j1)["projAngle"]))

    with open(sys.argv[2], "w") as f:
        columns = ["time_s"]
        for peer in PEERS:
            columns += [f"{peer}:{part}{c}" for part in ("forearm_", "hand_") for c in "wxyz"]
        columns.append("vqf+qmt-axis:axis_angle_deg")
        f.write(",".join(columns) + "\n")
        for k in range(len(t)):
            row = [t[k], *q_forearm[k], *q_hand[k], *q_forearm[k], *q_hand_corrected[k], axis_angle[k]]
            f.write(",".join(f"{v:.10g}" for v in row) + "\n")


if __name__ == "__main__":
    main()
