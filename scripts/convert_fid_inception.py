#!/usr/bin/python3
"""pytorch-fid's Inception weights -> a headforge checkpoint (the fid-inception kind of scripts/convert_weights.py;
framework/io/checkpoint, README.md "Checkpoint format"), keeping the PyTorch state-dict names.

    /usr/bin/python3 scripts/convert_weights.py --kind fid-inception pt_inception-2015-12-05-6726825d.pth OUT.h5

Kinds (one function each):
  fid-inception  pytorch-fid's FID Inception-v3 weights (torchvision Inception3 names, 1,008 classes, no aux
                 logits) -> model type fid_inception, read by `headforge eval fid|kid|features --weights OUT.h5`.
                 The state dict is first loaded strictly into pytorch-fid's network (scripts/inception_reference.py),
                 so a file of another layout is refused with torch's list of missing and unexpected keys.
Runs with Debian's python3-torch, python3-torchvision and python3-h5py (bash scripts/setup.sh --fixture-tools).
The output is written to a temporary name in the same folder and renamed into place.
"""

import argparse
import os
import subprocess
import sys

import h5py
import numpy as np
import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

FORMAT = "headforge-checkpoint"
FORMAT_VERSION = 1


def git_revision():
    try:
        root = os.path.dirname(os.path.abspath(__file__))
        return subprocess.check_output(["git", "-C", root, "rev-parse", "HEAD"], stderr=subprocess.DEVNULL,
                                       text=True).strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def text(s):
    """A fixed-length ASCII string, as headforge writes them (h5py's default, variable-length UTF-8, is another
    HDF5 character set that the C reader's ASCII memory type does not convert)."""
    return np.bytes_(s.encode("ascii", errors="replace") or b"\0")


def write_checkpoint(out, model_type, config_yaml, parameters, buffers):
    """A headforge checkpoint holding only a model: parameters and buffers (name -> numpy array) in order."""
    folder = os.path.dirname(os.path.abspath(out))
    tmp = os.path.join(folder, "." + os.path.basename(out) + ".tmp." + str(os.getpid()))
    try:
        with h5py.File(tmp, "w", track_order=True) as f:
            f.attrs["format"] = text(FORMAT)
            f.attrs["format_version"] = np.int64(FORMAT_VERSION)
            f.attrs["model_type"] = text(model_type)
            f.attrs["git_revision"] = text(git_revision())
            for key in ("step", "images_seen", "epoch"):
                f.attrs[key] = np.int64(0)
            f.attrs["elapsed_s"] = np.float64(0.0)
            f.create_dataset("config", data=text(config_yaml))
            model = f.create_group("model", track_order=True)
            for group, tensors in (("parameters", parameters), ("buffers", buffers)):
                g = model.create_group(group, track_order=True)
                for name, a in tensors:
                    g.create_dataset(name, data=a)
            f.create_group("optimizers", track_order=True)
            f.create_group("rng", track_order=True)
            data = f.create_group("data", track_order=True)
            for group in ("tensors", "counters", "scalars"):
                data.create_group(group, track_order=True)
        os.replace(tmp, out)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise


def as_numpy(t):
    a = t.detach().cpu().numpy()
    if a.dtype == np.float16 or a.dtype == np.float64:
        a = a.astype(np.float32)
    return np.array(a, order="C", copy=True)  # (ascontiguousarray would make 0-d arrays 1-d)


def convert_fid_inception(src, out):
    import inception_reference as ref

    state = torch.load(src, map_location="cpu")
    if isinstance(state, dict) and "state_dict" in state and not any(k.endswith(".weight") for k in state):
        state = state["state_dict"]
    net = ref.fid_inception_v3()
    try:
        net.load_state_dict(state, strict=True)
    except RuntimeError as e:
        sys.exit(f"headforge: error: {src}: not pytorch-fid's FID Inception weights: {e}")
    param_names = {n for n, _ in net.named_parameters()}
    parameters, buffers = [], []
    for name, t in net.state_dict().items():
        (parameters if name in param_names else buffers).append((name, as_numpy(t)))
    config = f"model: fid_inception\nsource: {os.path.basename(src)}\nclasses: 1008\n"
    write_checkpoint(out, "fid_inception", config, parameters, buffers)
    print(f"wrote {out}: {len(parameters)} parameters, {len(buffers)} buffers (model type fid_inception)")


