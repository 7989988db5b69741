#!/usr/bin/python3
"""Parity fixtures for the FID Inception-v3 (tests/models/fid_inception_test.cpp) and pytorch-fid's statistics format.

Run with Debian's interpreter (python3-torch, python3-torchvision, python3-scipy):
    /usr/bin/python3 scripts/make_inception_fixtures.py
The network is pytorch-fid's, built on torchvision's Inception3 (scripts/inception_reference.py), with headforge's
deterministic random weights for seed 7 (models/inception/random_weights.h; the real weights are not ours to
commit), run in float64 from the float32 weights and inputs. It writes, in the format of
scripts/make_torch_fixtures.py:
  - tests/fixtures/inception/fid_inception_pool3.hfx: x [2, 3, 40, 48] in [0, 1] -> y [2, 2048] (resize to 299,
    2x - 1, trunk, pool3), and x75 [1, 3, 75, 75] in [-1, 1] -> y75 (the trunk at its smallest input, no resize);
  - tests/fixtures/inception/fid_inception_blocks.hfx: each block type alone on a small input (Mixed_5b, Mixed_6a,
    Mixed_6b, Mixed_7a, Mixed_7b, Mixed_7c): x_<block> -> y_<block>;
and two pytorch-fid statistics files, tests/fixtures/inception/stats_{a,b}.npz (mu, sigma float64, 8-D, as
np.savez writes them; stats_b with np.savez_compressed), with the reference FID between them computed by
pytorch-fid's calculate_frechet_distance (scipy.linalg.sqrtm) in fid_reference.hfx.
"""

import os
import sys

import numpy as np
import torch
from scipy import linalg

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import inception_reference as ref  # noqa: E402
import make_torch_fixtures as base  # noqa: E402

base.OUT_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "fixtures", "inception")
SEED = 7


def frechet_distance(mu1, sigma1, mu2, sigma2, eps=1e-6):
    """pytorch-fid's calculate_frechet_distance, verbatim in substance."""
    diff = mu1 - mu2
    covmean, _ = linalg.sqrtm(sigma1.dot(sigma2), disp=False)
    if not np.isfinite(covmean).all():
        offset = np.eye(sigma1.shape[0]) * eps
        covmean = linalg.sqrtm((sigma1 + offset).dot(sigma2 + offset))
    if np.iscomplexobj(covmean):
        if not np.allclose(np.diagonal(covmean).imag, 0, atol=1e-3):
            raise ValueError("Imaginary component {}".format(np.max(np.abs(covmean.imag))))
        covmean = covmean.real
    return diff.dot(diff) + np.trace(sigma1) + np.trace(sigma2) - 2 * np.trace(covmean)


def statistics(rng, n, d, shift):
    f = rng.standard_normal((n, d)) @ rng.standard_normal((d, d)) * 0.5 + shift
    return np.mean(f, axis=0), np.cov(f, rowvar=False)


def main():
    os.makedirs(base.OUT_DIR, exist_ok=True)
    torch.manual_seed(SEED)
    net = ref.random_weights(ref.fid_inception_v3(), SEED).double()
    g = torch.Generator().manual_seed(11)
    with torch.no_grad():
        x = torch.rand(2, 3, 40, 48, generator=g).float()
        x75 = (torch.rand(1, 3, 75, 75, generator=g) * 2 - 1).float()
        sd = net.state_dict()
        names = "\n".join(f"{k}:{'x'.join(str(d) for d in v.shape)}" for k, v in sd.items())
        base.write_fixture("fid_inception_pool3", {
            "seed": base.ints(SEED), "state_dict_entries": base.ints(len(sd)),
            "state_dict_fnv1a64": np.array([ref.fnv1a64(names)], dtype=np.uint64).view(np.int64), "x": x, "y": ref.pool3(net, x.double()),
            "x75": x75, "y75": ref.trunk(net, x75.double())})
        blocks = {}
        for name, c, s in [("Mixed_5b", 192, 5), ("Mixed_6a", 288, 7), ("Mixed_6b", 768, 5), ("Mixed_7a", 768, 5),
                           ("Mixed_7b", 1280, 3), ("Mixed_7c", 2048, 3)]:
            xb = torch.rand(1, c, s, s, generator=g).float()  # non-negative, as the ReLUs before each block give
            blocks["x_" + name] = xb
            blocks["y_" + name] = getattr(net, name)(xb.double())
        blocks["seed"] = base.ints(SEED)
        base.write_fixture("fid_inception_blocks", blocks)

    rng = np.random.default_rng(5)
    mu_a, sigma_a = statistics(rng, 40, 8, 0.0)
    mu_b, sigma_b = statistics(rng, 30, 8, 0.3)
    np.savez(os.path.join(base.OUT_DIR, "stats_a.npz"), mu=mu_a, sigma=sigma_a)
    np.savez_compressed(os.path.join(base.OUT_DIR, "stats_b.npz"), mu=mu_b, sigma=sigma_b)
    base.write_fixture("fid_reference", {
        "mu_a": mu_a, "sigma_a": sigma_a, "mu_b": mu_b, "sigma_b": sigma_b,
        "fid": base.f64(frechet_distance(mu_a, sigma_a, mu_b, sigma_b))})


if __name__ == "__main__":
    main()
