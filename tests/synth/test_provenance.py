"""Renderer fingerprints: what they cover and how captures without one are described."""

from __future__ import annotations

import json

from griha.synth.provenance import describe, is_current, rendered_by, renderer_fingerprint


def test_fingerprint_is_stable_hex():
    fp = renderer_fingerprint()
    assert len(fp) == 12 and int(fp, 16) >= 0
    assert renderer_fingerprint() == fp


def test_captures_without_a_record_are_not_current(tmp_path):
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    (tmp_path / "b" / "synth.json").write_text(json.dumps({"generator": "griha.synth"}))
    (tmp_path / "c").mkdir()
    (tmp_path / "c" / "synth.json").write_text("{not json")
    for name in "abc":
        assert rendered_by(tmp_path / name) is None and not is_current(tmp_path / name)
    text = describe([tmp_path / n for n in "abc"])
    assert "3 of 3 captures are not by this checkout's renderer" in text
    assert "3 unrecorded (earlier renderer)" in text


def test_describe_all_current(tmp_path):
    (tmp_path / "synth.json").write_text(json.dumps({"renderer": renderer_fingerprint()}))
    assert describe([tmp_path]) == (f"Renders: all 1 captures by this checkout's renderer "
                                    f"`{renderer_fingerprint()}`.")
