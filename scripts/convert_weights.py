#!/usr/bin/python3
"""Converts third-party PyTorch weight files into headforge checkpoints (README "Checkpoint format"), keeping the
PyTorch state-dict names. One module a kind:

  /usr/bin/python3 scripts/convert_weights.py --kind fid-inception pt_inception-2015-12-05-6726825d.pth OUT.h5
      pytorch-fid's FID Inception-v3 -> model type fid_inception (scripts/convert_fid_inception.py), read by
      `headforge eval fid|kid|features --weights OUT.h5`
  /usr/bin/python3 scripts/convert_weights.py --kind real-esrgan IN.pth OUT.h5 [--act prelu|relu|leakyrelu]
      Real-ESRGAN / BasicSR RRDBNet or SRVGGNetCompact -> model type rrdbnet or srvgg
      (scripts/convert_real_esrgan.py), run by `headforge maps upscale --weights OUT.h5`, fine-tuned by
      `headforge train configs/small/superres.yaml --init OUT.h5`
  /usr/bin/python3 scripts/convert_weights.py --kind vgg19 vgg19-dcbb9e9d.pth OUT.h5
      torchvision's VGG19 -> model type vgg19 (scripts/convert_vgg19.py; features up to conv5_4), the perceptual
      term of stage superres: `headforge train configs/small/superres.yaml loss.perceptual_weight=1
      loss.perceptual_vgg19=OUT.h5`

Runs with Debian's python3-torch and python3-h5py (python3-torchvision for fid-inception; bash scripts/setup.sh
--fixture-tools). Each output is written to a temporary name in its folder and renamed into place.
"""

import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from convert_real_esrgan import ConversionError, convert_real_esrgan  # noqa: E402,F401 (make_superres_fixtures)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--kind", required=True, choices=["fid-inception", "real-esrgan", "vgg19"])
    p.add_argument("--act", default="prelu", choices=["prelu", "relu", "leakyrelu"],
                   help="real-esrgan: SRVGGNetCompact's activation when the file holds no PReLU weights")
    p.add_argument("input", help="the PyTorch weight file (.pth)")
    p.add_argument("output", help="the headforge checkpoint to write (.h5)")
    a = p.parse_args(argv)
    if not os.path.isfile(a.input):
        print(f"convert_weights: error: {a.input}: file not found", file=sys.stderr)
        return 1
    if a.kind == "fid-inception":
        from convert_fid_inception import convert_fid_inception  # needs torchvision only for this kind
        convert_fid_inception(a.input, a.output)  # prints what it wrote
        return 0
    try:
        if a.kind == "vgg19":
            from convert_vgg19 import convert_vgg19
            arch = convert_vgg19(a.input, a.output)
            print(f"convert_weights: wrote {a.output} (vgg19, width {arch['width']}, {arch['convs']} convs up to "
                  f"conv5_4)")
            return 0
        model_type, arch = convert_real_esrgan(a.input, a.output, a.act)
    except ConversionError as e:
        print(f"convert_weights: error: {e}", file=sys.stderr)
        return 1
    print(f"convert_weights: wrote {a.output} ({model_type}, " + ", ".join(f"{k} {v}" for k, v in arch.items()) + ")")
    return 0


if __name__ == "__main__":
    sys.exit(main())
