"""Weight averaging of exported weights files (griha.models.soup, train/average_weights.py)."""

import importlib.util

import pytest
import torch

from griha.models.layout_infer import LayoutPredictor
from griha.models.layout_module import export_layout_weights
from griha.models.nets.layoutnet import LayoutNet
from griha.models.soup import average_weights

from _helpers import REPO_ROOT

CFG = {"in_channels": 3, "width_mult": 1 / 32, "head_hidden": 8}
DATA = {"input_size": [32, 48], "lines": False}


def _export(path, seed, **cfg):
    torch.manual_seed(seed)
    net = LayoutNet(**{**CFG, **cfg})
    with torch.no_grad():  # non-trivial running statistics
        for m in net.modules():
            if isinstance(m, torch.nn.BatchNorm2d):
                m.running_mean.uniform_(-1, 1)
                m.num_batches_tracked.fill_(seed + 3)
    return export_layout_weights(net, {**CFG, **cfg}, DATA, path)


def test_average_is_the_mean_of_the_tensors_and_loads(tmp_path):
    a, b = _export(tmp_path / "a.pt", 0), _export(tmp_path / "b.pt", 1)
    blob = average_weights([a, b])
    sa = torch.load(a, weights_only=False)["state_dict"]
    sb = torch.load(b, weights_only=False)["state_dict"]
    for k, v in blob["state_dict"].items():
        assert v.dtype == sa[k].dtype
        if v.is_floating_point():
            want = ((sa[k].float() + sb[k].float()) / 2).to(v.dtype)
            assert torch.equal(v, want), k
        else:  # counters: the first file's
            assert torch.equal(v, sa[k])
    assert [s["path"] for s in blob["meta"]["average_of"]] == [str(a), str(b)]
    assert all(len(s["sha256"]) == 64 for s in blob["meta"]["average_of"])
    out = tmp_path / "soup.pt"
    torch.save(blob, out)
    pred = LayoutPredictor.from_weights(out)
    assert pred.input_size == (32, 48)


def test_mismatched_files_are_refused_by_name(tmp_path):
    a = _export(tmp_path / "a.pt", 0)
    other = _export(tmp_path / "wide.pt", 1, width_mult=1 / 16)
    with pytest.raises(ValueError, match=r"wide\.pt: field 'net'"):
        average_weights([a, other])
    with pytest.raises(ValueError, match="two weights files or more"):
        average_weights([a])
    with pytest.raises(FileNotFoundError, match="missing.pt"):
        average_weights([a, tmp_path / "missing.pt"])


def test_command_writes_the_average_and_keeps_existing_files(tmp_path, capsys):
    spec = importlib.util.spec_from_file_location("average_weights",
                                                  REPO_ROOT / "train" / "average_weights.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    main = module.main
    a, b = _export(tmp_path / "a.pt", 0), _export(tmp_path / "b.pt", 1)
    out = tmp_path / "out" / "soup.pt"
    assert main([str(out), str(a), str(b)]) == 0 and out.is_file()
    before = out.read_bytes()
    assert main([str(out), str(a), str(b)]) == 2
    assert "exists" in capsys.readouterr().err and out.read_bytes() == before
