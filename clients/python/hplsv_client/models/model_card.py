from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.feature_spec import FeatureSpec
    from ..models.model_card_evaluation import ModelCardEvaluation
    from ..models.model_card_training import ModelCardTraining


T = TypeVar("T", bound="ModelCard")


@_attrs_define
class ModelCard:
    """A model card (`models/<id>.json`), stored next to its ONNX file.

    Attributes:
        id (str): Model id, used in `model` of a plan request and in `/v1/models/{id}`. Example: queue-v8.
        scenario (str): The social scenario the model was trained for, or several joined by `+` (a model trained
            on a mixture of them, e.g. `queue+groups+walkers`): the layers it prices. Example: queue.
        onnx (str): ONNX file name, relative to the card. Example: queue-v8.onnx.
        features (FeatureSpec): The feature layout a model was trained on. Example: {'dim': 128, 'layout': 'people-ego',
            'slots': 8, 'version': 1}.
        actions (list[str]): Action order of the output columns. Example: ['forward', 'backward', 'turn_left',
            'turn_right'].
        k_s (float): Social penalty per zone step used in training; Q̂_s = clamp(1 + Q_s/k_s, 0, 1). Example: 1.0.
        w (float): Default weight of the social objective. Example: 10.0.
        k_thresh (float): Default confidence threshold of the social heuristic. Example: 0.5.
        gamma (float): Discount factor used in training. Example: 0.97.
        horizon_m (float): Q_s is evaluated only on states within this distance (m) of a person (a walker: of where
            they will be in the next 3 s) or of the goal when somebody is within twice this of it;
            c_s is 0 farther away, and 0 everywhere in a scene with nobody in it (the zone-reading
            ablation: within this of its zone's box). Example: 4.0.
        description (str | Unset): Free text for people. Example: Q_s of a DQN trained on random queues.
        onnx_sha256 (None | str | Unset): SHA-256 of the ONNX file, hex; a file that does not match is refused. Example:
            9f2c….
        c_floor (float | Unset): The learned cost's noise floor: the planner prices max(0, c − c_floor)/(1 − c_floor)
            of the network's c_s. 0 (the default, for cards written before it) keeps c_s as it is. Example: 0.03.
        training (ModelCardTraining | Unset): How the model was trained: the algorithm, the whole config, the seed, the
            ensemble, steps, wall time and the learning curve. Cards from other trainers may record other keys.
        evaluation (ModelCardEvaluation | Unset): The evaluation recorded when the model was made: the command that
            gives it and its table, a row per planner and set. Empty for models that were not evaluated.
    """

    id: str
    scenario: str
    onnx: str
    features: FeatureSpec
    actions: list[str]
    k_s: float
    w: float
    k_thresh: float
    gamma: float
    horizon_m: float
    description: str | Unset = UNSET
    onnx_sha256: None | str | Unset = UNSET
    c_floor: float | Unset = UNSET
    training: ModelCardTraining | Unset = UNSET
    evaluation: ModelCardEvaluation | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        id = self.id

        scenario = self.scenario

        onnx = self.onnx

        features = self.features.to_dict()

        actions = self.actions

        k_s = self.k_s

        w = self.w

        k_thresh = self.k_thresh

        gamma = self.gamma

        horizon_m = self.horizon_m

        description = self.description

        onnx_sha256: None | str | Unset
        if isinstance(self.onnx_sha256, Unset):
            onnx_sha256 = UNSET
        else:
            onnx_sha256 = self.onnx_sha256

        c_floor = self.c_floor

        training: dict[str, Any] | Unset = UNSET
        if not isinstance(self.training, Unset):
            training = self.training.to_dict()

        evaluation: dict[str, Any] | Unset = UNSET
        if not isinstance(self.evaluation, Unset):
            evaluation = self.evaluation.to_dict()

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "id": id,
                "scenario": scenario,
                "onnx": onnx,
                "features": features,
                "actions": actions,
                "k_s": k_s,
                "w": w,
                "k_thresh": k_thresh,
                "gamma": gamma,
                "horizon_m": horizon_m,
            }
        )
        if description is not UNSET:
            field_dict["description"] = description
        if onnx_sha256 is not UNSET:
            field_dict["onnx_sha256"] = onnx_sha256
        if c_floor is not UNSET:
            field_dict["c_floor"] = c_floor
        if training is not UNSET:
            field_dict["training"] = training
        if evaluation is not UNSET:
            field_dict["evaluation"] = evaluation

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.feature_spec import FeatureSpec  # noqa: PLC0415
        from ..models.model_card_evaluation import ModelCardEvaluation  # noqa: PLC0415
        from ..models.model_card_training import ModelCardTraining  # noqa: PLC0415

        d = dict(src_dict)
        id = d.pop("id")

        scenario = d.pop("scenario")

        onnx = d.pop("onnx")

        features = FeatureSpec.from_dict(d.pop("features"))

        actions = cast(list[str], d.pop("actions"))

        k_s = d.pop("k_s")

        w = d.pop("w")

        k_thresh = d.pop("k_thresh")

        gamma = d.pop("gamma")

        horizon_m = d.pop("horizon_m")

        description = d.pop("description", UNSET)

        def _parse_onnx_sha256(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        onnx_sha256 = _parse_onnx_sha256(d.pop("onnx_sha256", UNSET))

        c_floor = d.pop("c_floor", UNSET)

        _training = d.pop("training", UNSET)
        training: ModelCardTraining | Unset
        if isinstance(_training, Unset):
            training = UNSET
        else:
            training = ModelCardTraining.from_dict(_training)

        _evaluation = d.pop("evaluation", UNSET)
        evaluation: ModelCardEvaluation | Unset
        if isinstance(_evaluation, Unset):
            evaluation = UNSET
        else:
            evaluation = ModelCardEvaluation.from_dict(_evaluation)

        model_card = cls(
            id=id,
            scenario=scenario,
            onnx=onnx,
            features=features,
            actions=actions,
            k_s=k_s,
            w=w,
            k_thresh=k_thresh,
            gamma=gamma,
            horizon_m=horizon_m,
            description=description,
            onnx_sha256=onnx_sha256,
            c_floor=c_floor,
            training=training,
            evaluation=evaluation,
        )

        model_card.additional_properties = d
        return model_card

    @property
    def additional_keys(self) -> list[str]:
        return list(self.additional_properties.keys())

    def __getitem__(self, key: str) -> Any:
        return self.additional_properties[key]

    def __setitem__(self, key: str, value: Any) -> None:
        self.additional_properties[key] = value

    def __delitem__(self, key: str) -> None:
        del self.additional_properties[key]

    def __contains__(self, key: str) -> bool:
        return key in self.additional_properties
