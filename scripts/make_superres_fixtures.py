#!/usr/bin/python3
"""PyTorch parity fixtures for super-resolution (tests/models/superres_parity_test.cpp, tests/ops/resize_bicubic_test.cpp).

Run with Debian's interpreter (python3-torch; there is no basicsr package, so the modules are written out here as in
XPixelGroup/BasicSR basicsr/archs/rrdbnet_arch.py + arch_util.py and xinntao/Real-ESRGAN realesrgan/archs/
srvgg_arch.py + discriminator_arch.py, with their official parameter names):
    /usr/bin/python3 scripts/make_superres_fixtures.py
It rewrites tests/fixtures/superres/ deterministically (fixed seeds), in the format of scripts/make_torch_fixtures.py:
  - rrdbnet_x4, rrdbnet_x2, rrdbnet_x1, srvgg_x4, unet_discriminator_sn: module_case (state dict, forward, the
    gradients in x and every parameter, spectral norm's u and v after a training forward), float64 references;
  - bicubic_{up,down,aa_up,aa_down}: F.interpolate(mode="bicubic", align_corners=False, antialias=...);
  - converted_{rrdbnet_x4,rrdbnet_x2,srvgg_x4}.h5: state dicts of randomly initialised modules saved as official
    files are ('params_ema', 'params', a bare dict), run through scripts/convert_weights.py --kind real-esrgan, and
    converted_*_ref.hfx with a fixed image x and the module's float32 output y (the tests ask for 1e-4).
"""

import os
import sys
import tempfile

import torch
import torch.nn as nn
import torch.nn.functional as F
from torch.nn.utils import spectral_norm

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import convert_weights  # noqa: E402
import make_torch_fixtures as base  # noqa: E402

base.OUT_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "fixtures", "superres")


# --- BasicSR basicsr/archs/arch_util.py + rrdbnet_arch.py --------------------------------------------------------

@torch.no_grad()
def default_init_weights(module_list, scale=1, bias_fill=0, **kwargs):
    if not isinstance(module_list, list):
        module_list = [module_list]
    for module in module_list:
        for m in module.modules():
            if isinstance(m, nn.Conv2d):
                nn.init.kaiming_normal_(m.weight, **kwargs)
                m.weight.data *= scale
                if m.bias is not None:
                    m.bias.data.fill_(bias_fill)


def make_layer(basic_block, num_basic_block, **kwarg):
    return nn.Sequential(*[basic_block(**kwarg) for _ in range(num_basic_block)])


def pixel_unshuffle(x, scale):
    b, c, hh, hw = x.size()
    out_channel = c * (scale**2)
    assert hh % scale == 0 and hw % scale == 0
    h = hh // scale
    w = hw // scale
    x_view = x.view(b, c, h, scale, w, scale)
    return x_view.permute(0, 1, 3, 5, 2, 4).reshape(b, out_channel, h, w)


class ResidualDenseBlock(nn.Module):
    def __init__(self, num_feat=64, num_grow_ch=32):
        super().__init__()
        self.conv1 = nn.Conv2d(num_feat, num_grow_ch, 3, 1, 1)
        self.conv2 = nn.Conv2d(num_feat + num_grow_ch, num_grow_ch, 3, 1, 1)
        self.conv3 = nn.Conv2d(num_feat + 2 * num_grow_ch, num_grow_ch, 3, 1, 1)
        self.conv4 = nn.Conv2d(num_feat + 3 * num_grow_ch, num_grow_ch, 3, 1, 1)
        self.conv5 = nn.Conv2d(num_feat + 4 * num_grow_ch, num_feat, 3, 1, 1)
        self.lrelu = nn.LeakyReLU(negative_slope=0.2, inplace=True)
        default_init_weights([self.conv1, self.conv2, self.conv3, self.conv4, self.conv5], 0.1)

    def forward(self, x):
        x1 = self.lrelu(self.conv1(x))
        x2 = self.lrelu(self.conv2(torch.cat((x, x1), 1)))
        x3 = self.lrelu(self.conv3(torch.cat((x, x1, x2), 1)))
        x4 = self.lrelu(self.conv4(torch.cat((x, x1, x2, x3), 1)))
        x5 = self.conv5(torch.cat((x, x1, x2, x3, x4), 1))
        return x5 * 0.2 + x


class RRDB(nn.Module):
    def __init__(self, num_feat, num_grow_ch=32):
        super().__init__()
        self.rdb1 = ResidualDenseBlock(num_feat, num_grow_ch)
        self.rdb2 = ResidualDenseBlock(num_feat, num_grow_ch)
        self.rdb3 = ResidualDenseBlock(num_feat, num_grow_ch)

    def forward(self, x):
        out = self.rdb1(x)
        out = self.rdb2(out)
        out = self.rdb3(out)
        return out * 0.2 + x


class RRDBNet(nn.Module):
    def __init__(self, num_in_ch, num_out_ch, scale=4, num_feat=64, num_block=23, num_grow_ch=32):
        super().__init__()
        self.scale = scale
        if scale == 2:
            num_in_ch = num_in_ch * 4
        elif scale == 1:
            num_in_ch = num_in_ch * 16
        self.conv_first = nn.Conv2d(num_in_ch, num_feat, 3, 1, 1)
        self.body = make_layer(RRDB, num_block, num_feat=num_feat, num_grow_ch=num_grow_ch)
        self.conv_body = nn.Conv2d(num_feat, num_feat, 3, 1, 1)
        self.conv_up1 = nn.Conv2d(num_feat, num_feat, 3, 1, 1)
        self.conv_up2 = nn.Conv2d(num_feat, num_feat, 3, 1, 1)
        self.conv_hr = nn.Conv2d(num_feat, num_feat, 3, 1, 1)
        self.conv_last = nn.Conv2d(num_feat, num_out_ch, 3, 1, 1)
        self.lrelu = nn.LeakyReLU(negative_slope=0.2, inplace=True)

    def forward(self, x):
        if self.scale == 2:
            feat = pixel_unshuffle(x, scale=2)
        elif self.scale == 1:
            feat = pixel_unshuffle(x, scale=4)
        else:
            feat = x
        feat = self.conv_first(feat)
        body_feat = self.conv_body(self.body(feat))
        feat = feat + body_feat
        feat = self.lrelu(self.conv_up1(F.interpolate(feat, scale_factor=2, mode='nearest')))
        feat = self.lrelu(self.conv_up2(F.interpolate(feat, scale_factor=2, mode='nearest')))
        out = self.conv_last(self.lrelu(self.conv_hr(feat)))
        return out


# --- Real-ESRGAN realesrgan/archs/srvgg_arch.py + discriminator_arch.py ------------------------------------------

class SRVGGNetCompact(nn.Module):
    def __init__(self, num_in_ch=3, num_out_ch=3, num_feat=64, num_conv=16, upscale=4, act_type='prelu'):
        super(SRVGGNetCompact, self).__init__()
        self.num_in_ch = num_in_ch
        self.num_out_ch = num_out_ch
        self.num_feat = num_feat
        self.num_conv = num_conv
        self.upscale = upscale
        self.act_type = act_type
        self.body = nn.ModuleList()
        self.body.append(nn.Conv2d(num_in_ch, num_feat, 3, 1, 1))
        if act_type == 'relu':
            activation = nn.ReLU(inplace=True)
        elif act_type == 'prelu':
            activation = nn.PReLU(num_parameters=num_feat)
        elif act_type == 'leakyrelu':
            activation = nn.LeakyReLU(negative_slope=0.1, inplace=True)
        self.body.append(activation)
        for _ in range(num_conv):
            self.body.append(nn.Conv2d(num_feat, num_feat, 3, 1, 1))
            if act_type == 'relu':
                activation = nn.ReLU(inplace=True)
            elif act_type == 'prelu':
                activation = nn.PReLU(num_parameters=num_feat)
            elif act_type == 'leakyrelu':
                activation = nn.LeakyReLU(negative_slope=0.1, inplace=True)
            self.body.append(activation)
        self.body.append(nn.Conv2d(num_feat, num_out_ch * upscale * upscale, 3, 1, 1))
        self.upsampler = nn.PixelShuffle(upscale)

    def forward(self, x):
        out = x
        for i in range(0, len(self.body)):
            out = self.body[i](out)
        out = self.upsampler(out)
        base = F.interpolate(x, scale_factor=self.upscale, mode='nearest')
        out += base
        return out


class UNetDiscriminatorSN(nn.Module):
    def __init__(self, num_in_ch, num_feat=64, skip_connection=True):
        super(UNetDiscriminatorSN, self).__init__()
        self.skip_connection = skip_connection
        norm = spectral_norm
        self.conv0 = nn.Conv2d(num_in_ch, num_feat, kernel_size=3, stride=1, padding=1)
        self.conv1 = norm(nn.Conv2d(num_feat, num_feat * 2, 4, 2, 1, bias=False))
        self.conv2 = norm(nn.Conv2d(num_feat * 2, num_feat * 4, 4, 2, 1, bias=False))
        self.conv3 = norm(nn.Conv2d(num_feat * 4, num_feat * 8, 4, 2, 1, bias=False))
        self.conv4 = norm(nn.Conv2d(num_feat * 8, num_feat * 4, 3, 1, 1, bias=False))
        self.conv5 = norm(nn.Conv2d(num_feat * 4, num_feat * 2, 3, 1, 1, bias=False))
        self.conv6 = norm(nn.Conv2d(num_feat * 2, num_feat, 3, 1, 1, bias=False))
        self.conv7 = norm(nn.Conv2d(num_feat, num_feat, 3, 1, 1, bias=False))
        self.conv8 = norm(nn.Conv2d(num_feat, num_feat, 3, 1, 1, bias=False))
        self.conv9 = nn.Conv2d(num_feat, 1, 3, 1, 1)

    def forward(self, x):
        x0 = F.leaky_relu(self.conv0(x), negative_slope=0.2, inplace=True)
        x1 = F.leaky_relu(self.conv1(x0), negative_slope=0.2, inplace=True)
        x2 = F.leaky_relu(self.conv2(x1), negative_slope=0.2, inplace=True)
        x3 = F.leaky_relu(self.conv3(x2), negative_slope=0.2, inplace=True)
        x3 = F.interpolate(x3, scale_factor=2, mode='bilinear', align_corners=False)
        x4 = F.leaky_relu(self.conv4(x3), negative_slope=0.2, inplace=True)
        if self.skip_connection:
            x4 = x4 + x2
        x4 = F.interpolate(x4, scale_factor=2, mode='bilinear', align_corners=False)
        x5 = F.leaky_relu(self.conv5(x4), negative_slope=0.2, inplace=True)
        if self.skip_connection:
            x5 = x5 + x1
        x5 = F.interpolate(x5, scale_factor=2, mode='bilinear', align_corners=False)
        x6 = F.leaky_relu(self.conv6(x5), negative_slope=0.2, inplace=True)
        if self.skip_connection:
            x6 = x6 + x0
        out = F.leaky_relu(self.conv7(x6), negative_slope=0.2, inplace=True)
        out = F.leaky_relu(self.conv8(out), negative_slope=0.2, inplace=True)
        out = self.conv9(out)
        return out


# --- cases --------------------------------------------------------------------------------------------------------

def randomise_prelu(net, gen):
    with torch.no_grad():
        for m in net.modules():
            if isinstance(m, nn.PReLU):
                m.weight.copy_(torch.rand(m.weight.shape, generator=gen) * 0.5)


def module_cases():
    single = lambda y: [y]  # noqa: E731
    torch.manual_seed(1301)
    base.module_case("rrdbnet_x4", 1311, RRDBNet(3, 3, 4, num_feat=8, num_block=1, num_grow_ch=4).double().train(),
                     base.Case(1312).randn(1, 3, 6, 6), single)
    torch.manual_seed(1302)
    base.module_case("rrdbnet_x2", 1321, RRDBNet(1, 1, 2, num_feat=6, num_block=1, num_grow_ch=4).double().train(),
                     base.Case(1322).randn(1, 1, 8, 6), single)
    torch.manual_seed(1303)
    base.module_case("rrdbnet_x1", 1331, RRDBNet(3, 3, 1, num_feat=4, num_block=1, num_grow_ch=4).double().train(),
                     base.Case(1332).randn(1, 3, 8, 8), single)
    torch.manual_seed(1304)
    srvgg = SRVGGNetCompact(3, 3, num_feat=8, num_conv=2, upscale=4, act_type='prelu')
    randomise_prelu(srvgg, torch.Generator().manual_seed(1340))
    base.module_case("srvgg_x4", 1341, srvgg.double().train(), base.Case(1342).randn(2, 3, 5, 6), single)
    torch.manual_seed(1305)
    base.module_case("unet_discriminator_sn", 1351, UNetDiscriminatorSN(3, num_feat=4).double().train(),
                     base.Case(1352).randn(2, 3, 16, 16), single)


def bicubic_case(name, seed, shape, size, antialias):
    x = base.Case(seed).randn(*shape)
    y = F.interpolate(x.double(), size=size, mode="bicubic", align_corners=False, antialias=antialias)
    base.write_fixture(name, {"x": x, "y": y, "size": base.ints(*size), "antialias": base.ints(int(antialias))})


def bicubic_cases():
    bicubic_case("bicubic_up", 1361, (1, 2, 5, 7), (13, 11), False)
    bicubic_case("bicubic_down", 1362, (2, 1, 16, 12), (5, 4), False)
    bicubic_case("bicubic_aa_up", 1363, (1, 2, 5, 7), (13, 11), True)
    bicubic_case("bicubic_aa_down", 1364, (2, 1, 16, 12), (4, 3), True)
    bicubic_case("bicubic_aa_down4", 1365, (1, 3, 32, 32), (8, 8), True)


def converted_case(name, net, wrap, x):
    """net's state dict saved as an official file (wrap: 'params_ema', 'params' or None), converted; the reference
    output of net (float32, eval) on x."""
    net = net.float().eval()
    sd = net.state_dict()
    with tempfile.TemporaryDirectory() as d:
        pth = os.path.join(d, name + ".pth")
        torch.save({wrap: sd} if wrap else sd, pth)
        convert_weights.convert_real_esrgan(pth, os.path.join(base.OUT_DIR, name + ".h5"))
    with torch.no_grad():
        y = net(x.double().float()).double()
    base.write_fixture(name + "_ref", {"x": x, "y": y})


def converted_cases():
    torch.manual_seed(1371)  # the small config's RRDBNet (configs/small/superres.yaml), so --init can take it
    converted_case("converted_rrdbnet_x4", RRDBNet(3, 3, 4, num_feat=16, num_block=2, num_grow_ch=8), "params_ema",
                   base.Case(1372).rand(1, 3, 12, 10))
    torch.manual_seed(1373)
    converted_case("converted_rrdbnet_x2", RRDBNet(3, 3, 2, num_feat=8, num_block=1, num_grow_ch=4), "params",
                   base.Case(1374).rand(1, 3, 10, 8))
    torch.manual_seed(1375)
    srvgg = SRVGGNetCompact(3, 3, num_feat=8, num_conv=3, upscale=4, act_type='prelu')
    randomise_prelu(srvgg, torch.Generator().manual_seed(1376))
    converted_case("converted_srvgg_x4", srvgg, None, base.Case(1377).rand(1, 3, 9, 11))


def main():
    os.makedirs(base.OUT_DIR, exist_ok=True)
    module_cases()
    bicubic_cases()
    converted_cases()


if __name__ == "__main__":
    main()
