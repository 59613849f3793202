"""Golden vectors for the Rust VQF (crates/fusion/src/vqf): the reference
implementation (PyPI vqf, the C++ core in double precision) run on a real
recording, inputs and outputs written with full precision.

    .venv-peers/bin/python bench/peers/golden.py RECORDING OUT.csv SAMPLES [PARAM=VALUE ...]

PARAM=VALUE pairs override VQF parameters (reference names, e.g. biasClip=10);
they are written on the file's first line as `# PARAM=VALUE`.

scripts/bench.sh peers regenerates the committed file from
../shared/data/real/song-pitch_slow.rec.csv.gz."""

import sys

import numpy as np
from vqf import VQF

from recording import read

TS_S = 0.01  # the recordings' nominal 100 Hz


def main():
    path, out = sys.argv[1], sys.argv[2]
    samples = int(sys.argv[3])
    params = {k: float(v) for k, v in (a.split("=", 1) for a in sys.argv[4:])}
    _, sensors = read(path)
    with open(out, "w") as f:
        for key, value in params.items():
            f.write(f"# {key}={value!r}\n")
        f.write("sensor,gx,gy,gz,ax,ay,az,qw,qx,qy,qz,bx,by,bz,bias_sigma,rest\n")
        for sensor in sorted(sensors):
            s = sensors[sensor]
            gyr = np.ascontiguousarray(s["gyr_rad_s"][:samples])
            acc = np.ascontiguousarray(s["acc_m_s2"][:samples])
            result = VQF(TS_S, **params).updateBatch(gyr, acc)
            for k in range(len(gyr)):
                values = [*gyr[k], *acc[k], *result["quat6D"][k], *result["bias"][k], result["biasSigma"][k]]
                f.write(sensor + "," + ",".join(repr(float(v)) for v in values) + f",{int(result['restDetected'][k])}\n")


if __name__ == "__main__":
    main()
