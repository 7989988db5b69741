#!/usr/bin/python3
"""Real-ESRGAN / BasicSR weights -> headforge checkpoints (the real-esrgan kind of scripts/convert_weights.py).

  /usr/bin/python3 scripts/convert_weights.py --kind real-esrgan IN.pth OUT.h5 [--act prelu|relu|leakyrelu]

--kind real-esrgan reads a Real-ESRGAN / BasicSR weight file (a state dict, or a dict holding one under
'params_ema' (preferred) or 'params'): RealESRGAN_x4plus.pth, RealESRGAN_x2plus.pth (RRDBNet) and
realesr-general-x4v3.pth (SRVGGNetCompact). The architecture comes from the state dict's shapes:
  RRDBNet:          num_out_ch = conv_last's outputs, in = out; conv_first's inputs / in = 1, 4, 16 -> scale 4, 2, 1;
                    num_feat = conv_first's outputs, num_block = the body.<i> entries, num_grow_ch = rdb1.conv1's outputs;
  SRVGGNetCompact:  num_in_ch = body.0's inputs, num_feat = body.0's outputs, num_conv = the 4-d body.<i>.weight
                    entries - 2, upscale = sqrt(the last conv's outputs / in); act_type prelu when body.1.weight
                    exists, else --act (relu or leakyrelu hold no weights, so the file cannot tell).
It writes a headforge checkpoint (README "Checkpoint format"; models/superres/superres_model.h) with model type
rrdbnet or srvgg: /model/parameters/G.<official name> (float32, the official names unchanged), the buffers
arch.G.<option> and task.* (no maps: imported weights were not trained on a dataset), empty optimiser, random
stream and data-cursor groups. `headforge maps upscale --weights OUT.h5` runs it; `headforge train
configs/small/superres.yaml --init OUT.h5` fine-tunes it (names and shapes checked there).
The file is written to a temporary name in the target folder and renamed, so a failure leaves nothing behind.
"""

import argparse
import math
import os
import re
import sys
import tempfile

import h5py
import numpy as np
import torch


class ConversionError(Exception):
    pass


def load_state_dict(path):
    try:
        obj = torch.load(path, map_location="cpu")
    except Exception as e:  # noqa: BLE001 - any unreadable file is the same user error
        raise ConversionError(f"{path}: cannot read it as a PyTorch file ({e})")
    if isinstance(obj, dict) and "params_ema" in obj:
        obj = obj["params_ema"]
    elif isinstance(obj, dict) and "params" in obj:
        obj = obj["params"]
    if not isinstance(obj, dict) or not all(isinstance(v, torch.Tensor) for v in obj.values()):
        raise ConversionError(f"{path}: not a state dict (nor a dict with 'params_ema' or 'params')")
    return obj


def rrdbnet_arch(sd, path):
    out_ch = sd["conv_last.weight"].shape[0]
    first_in = sd["conv_first.weight"].shape[1]
    ratio = first_in // out_ch
    scales = {1: 4, 4: 2, 16: 1}
    if first_in % out_ch or ratio not in scales:
        raise ConversionError(f"{path}: conv_first takes {first_in} channels for {out_ch} output channels; expected "
                              f"1, 4 or 16 times as many (scale 4, 2, 1)")
    blocks = {int(m.group(1)) for k in sd for m in [re.match(r"body\.(\d+)\.", k)] if m}
    if not blocks or sorted(blocks) != list(range(len(blocks))):
        raise ConversionError(f"{path}: no contiguous body.<i> RRDB entries")
    return {"scale": scales[ratio], "num_feat": sd["conv_first.weight"].shape[0], "num_block": len(blocks),
            "num_grow_ch": sd["body.0.rdb1.conv1.weight"].shape[0]}, out_ch


def srvgg_arch(sd, path, act):
    convs = sorted(int(m.group(1)) for k, v in sd.items() for m in [re.match(r"body\.(\d+)\.weight$", k)]
                   if m and v.dim() == 4)
    if len(convs) < 2:
        raise ConversionError(f"{path}: SRVGGNetCompact needs at least two body convs")
    in_ch = sd["body.0.weight"].shape[1]
    last_out = sd[f"body.{convs[-1]}.weight"].shape[0]
    up = int(round(math.sqrt(last_out / in_ch)))
    if up * up * in_ch != last_out:
        raise ConversionError(f"{path}: the last conv gives {last_out} channels, not in_ch x upscale^2 for "
                              f"in_ch {in_ch}")
    if "body.1.weight" in sd:
        act = "prelu"
    elif act == "prelu":
        raise ConversionError(f"{path}: no PReLU weights (body.1.weight): give --act relu or --act leakyrelu")
    return {"scale": up, "num_feat": sd["body.0.weight"].shape[0], "num_conv": len(convs) - 2,
            "act_type": act}, in_ch


def arch_of(sd, path, act):
    if "conv_first.weight" in sd and "conv_last.weight" in sd:
        arch, ch = rrdbnet_arch(sd, path)
        return "rrdbnet", arch, ch
    if "body.0.weight" in sd:
        arch, ch = srvgg_arch(sd, path, act)
        return "srvgg", arch, ch
    raise ConversionError(f"{path}: neither RRDBNet (conv_first, body.<i>.rdb<j>, conv_last) nor SRVGGNetCompact "
                          f"(body.<i>) parameter names")


def record_tensor(value):
    if isinstance(value, str):
        return np.frombuffer(value.encode("utf-8"), dtype=np.uint8).copy()
    return np.array([value], dtype=np.int64)


def write_checkpoint(out_path, model_type, sd, arch, channels, source):
    """The checkpoint layout of framework/io/checkpoint/checkpoint.cpp, written with h5py."""
    folder = os.path.dirname(os.path.abspath(out_path))
    fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(out_path) + ".tmp.", dir=folder)
    os.close(fd)
    try:
        with h5py.File(tmp, "w", track_order=True) as f:
            f.attrs.create("format", np.bytes_("headforge-checkpoint"))
            f.attrs.create("format_version", np.int64(1))
            f.attrs.create("model_type", np.bytes_(model_type))
            f.attrs.create("git_revision", np.bytes_("unknown"))
            for k in ("step", "images_seen", "epoch"):
                f.attrs.create(k, np.int64(0))
            f.attrs.create("elapsed_s", np.float64(0.0))
            f.create_dataset("config", data=np.bytes_(
                f"# converted by scripts/convert_weights.py --kind real-esrgan from {os.path.basename(source)}\n"
                f"stage: superres\nmodel:\n  type: {model_type}\n" +
                "".join(f"  {k}: {v}\n" for k, v in arch.items())))
            model = f.create_group("model", track_order=True)
            params = model.create_group("parameters", track_order=True)
            for k, v in sd.items():
                params.create_dataset("G." + k, data=v.detach().cpu().float().numpy())
            buffers = model.create_group("buffers", track_order=True)
            for k, v in arch.items():
                buffers.create_dataset("arch.G." + k, data=record_tensor(v))
            buffers.create_dataset("task.maps", data=np.zeros([0], dtype=np.uint8))
            buffers.create_dataset("task.map_scale", data=np.zeros([0], dtype=np.float64))
            buffers.create_dataset("task.channels", data=np.array([channels], dtype=np.int64))
            buffers.create_dataset("task.res", data=np.array([0], dtype=np.int64))
            buffers.create_dataset("task.patch", data=np.array([0], dtype=np.int64))
            buffers.create_dataset("task.blur", data=np.array([0.0], dtype=np.float64))
            f.create_group("optimizers", track_order=True)
            f.create_group("rng", track_order=True)
            data = f.create_group("data", track_order=True)
            for g in ("tensors", "counters", "scalars"):
                data.create_group(g, track_order=True)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp's 0600 would make the result private
        os.replace(tmp, out_path)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise


def convert_real_esrgan(in_path, out_path, act="prelu"):
    sd = load_state_dict(in_path)
    model_type, arch, channels = arch_of(sd, in_path, act)
    write_checkpoint(out_path, model_type, sd, arch, channels, in_path)
    return model_type, arch
