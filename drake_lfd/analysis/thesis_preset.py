"""The thesis's own settings as one typed YAML (`examples/thesis_preset.yaml`), and the numbers it
publishes (`data/thesis/published.yaml`, each with its table), for `drake-lfd thesis`."""

from dataclasses import dataclass, field
from typing import Optional

from drake_lfd.errors import ConfigError
from drake_lfd.io.yaml_config import load_typed_yaml
from drake_lfd.learning.training import HMM_VARIANTS, TrainingConfig, parse_components
from drake_lfd.preprocess.config import PreprocessConfig


@dataclass
class ThesisPreset:
    # The preprocessing (every field of examples/preprocess.yaml).
    preprocess: PreprocessConfig = field(default_factory=PreprocessConfig)
    # The switcher: force features (2, 3, 6), Gaussians per state, the HMM variant, the point the
    # wrench is taken about ("tool" or "sensor").
    n_features: int = 2
    n_mixtures: int = 2
    hmm_variant: str = "best-single-demo"
    wrench_point: str = "sensor"
    # The pose GMM's components per primitive: "auto" (BIC over min..max) or a count.
    components: str = "auto"
    min_components: int = 3
    max_components: int = 35
    # The component counts of tables 5.3 / 5.4.
    evaluate_components: list[int] = field(default_factory=lambda: [5, 10, 15, 20, 30])

    def validate(self, where="thesis preset"):
        self.preprocess.validate(where)
        if self.hmm_variant not in HMM_VARIANTS:
            raise ConfigError(f"{where}: field 'hmm_variant' = {self.hmm_variant!r}: expected one of {HMM_VARIANTS}")
        if not 1 <= self.min_components <= self.max_components:
            raise ConfigError(f"{where}: fields 'min_components'/'max_components': expected 1 <= min <= max")
        if not self.evaluate_components or min(self.evaluate_components) < 1:
            raise ConfigError(f"{where}: field 'evaluate_components': expected positive counts")
        parse_components(self.components)
        return self

    def training_config(self):
        return TrainingConfig(n_features=self.n_features, n_mixtures=self.n_mixtures,
                              components=parse_components(self.components),
                              candidates=tuple(range(self.min_components, self.max_components + 1)),
                              hmm_variant=self.hmm_variant, wrench_point=self.wrench_point)


@dataclass
class PublishedHmmRow:
    table: str = ""
    split: str = ""
    force_components: int = 0
    gaussians: int = 0
    accuracy: Optional[float] = None
    precision: Optional[float] = None
    recall: Optional[float] = None
    f1: Optional[float] = None


@dataclass
class PublishedPoseRow:
    table: str = ""
    split: str = ""
    gaussians: int = 0
    position_mse: Optional[float] = None
    position_rmse: Optional[float] = None
    position_variance: Optional[float] = None
    orientation_mse: Optional[float] = None
    orientation_rmse: Optional[float] = None
    orientation_variance: Optional[float] = None


@dataclass
class PublishedNumbers:
    hmm: list[PublishedHmmRow] = field(default_factory=list)
    gmr: list[PublishedPoseRow] = field(default_factory=list)
    integrated: list[PublishedPoseRow] = field(default_factory=list)

    def validate(self, where="published numbers"):
        for part in ("hmm", "gmr", "integrated"):
            for row in getattr(self, part):
                if row.split not in ("train", "test") or not row.table:
                    raise ConfigError(f"{where}: {part}: every row needs its table and a split train/test, got {row}")
        return self


def load_thesis_preset(path):
    """ThesisPreset from YAML (Drake's typed loader: unknown or mistyped fields are errors)."""
    return load_typed_yaml(path, ThesisPreset, ConfigError, what="thesis preset")


def load_published_numbers(path):
    """PublishedNumbers from YAML: the thesis's numbers by table."""
    return load_typed_yaml(path, PublishedNumbers, ConfigError, what="published numbers")
