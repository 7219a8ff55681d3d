"""Paper tables on the synthetic benchmark (Hydra; see configs/tables.yaml for the commands)."""

from __future__ import annotations

import re
from pathlib import Path

import hydra
from omegaconf import DictConfig, OmegaConf

REPO = Path(__file__).resolve().parents[1]


def _abs(p: str) -> Path:
    path = Path(p)
    return path if path.is_absolute() else REPO / path


def run(cfg: DictConfig) -> dict:
    from griha.evaluation.plans import PlanSetting, run_plan_setting, setting_tag, write_json
    from griha.evaluation.tables import render_all
    from griha.runrecord import git_commit

    results = _abs(cfg.results_dir)
    if cfg.stage == "render":
        text = render_all(results, git_commit())
        if cfg.update_readme:
            readme = REPO / "README.md"
            body = readme.read_text()
            block = "<!-- RESULTS -->\n" + text + "<!-- /RESULTS -->"
            body = re.sub(r"<!-- RESULTS -->.*?<!-- /RESULTS -->", lambda _: block, body,
                          flags=re.S) if "<!-- /RESULTS -->" in body \
                else body.replace("<!-- RESULTS -->", block)
            readme.write_text(body)
        print(text)
        return {}
    if cfg.stage != "plans":
        raise ValueError(f"stage: expected 'plans' or 'render', got {cfg.stage!r}")
    setting = PlanSetting(
        preset=cfg.dataset, method=cfg.method, inputs=cfg.inputs, device=cfg.device,
        pose_noise=bool(cfg.pose_noise), clutter=cfg.clutter, floors=int(cfg.floors),
        seed=int(cfg.seed), width=int(cfg.width), height=int(cfg.height),
        options=OmegaConf.to_container(cfg.options, resolve=True),
        doors=cfg.get("doors"), l_shaped=cfg.get("l_shaped"),
    )
    out = run_plan_setting(setting, _abs(cfg.cache_dir))
    out["commit"] = git_commit()
    out["config"] = OmegaConf.to_container(cfg, resolve=True)
    path = write_json(results / "runs" / "plans" / f"{setting_tag(setting)}.json", out)
    print(f"{setting_tag(setting)}: area MAPE {out['area_mape']:.2f} %, aspect MAPE "
          f"{out['aspect_mape']:.2f} %, {out['ms_per_room']:.1f} ms/room -> {path}")
    return {"area_mape": out["area_mape"], "aspect_mape": out["aspect_mape"]}


@hydra.main(version_base="1.3", config_path="../configs", config_name="tables")
def main(cfg: DictConfig) -> None:
    run(cfg)


if __name__ == "__main__":
    main()
