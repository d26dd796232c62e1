#!/usr/bin/env python3
"""python3-onnx's view of exported models: the checker (full_check) and strict shape inference
must accept each file, its inputs and output must be the ones cfsnav-export names, and the
inferred `command` must be [batch, 3], the batch the inputs declare.

  check_onnx.py MODEL.onnx [MODEL2.onnx ...]

Prints one line per model; exit 1 when one is refused, 2 when python3-onnx is missing.
"""
import sys

try:
    import onnx
    import onnx.checker
    import onnx.shape_inference
except ImportError as e:
    print(f"check_onnx.py: python3-onnx is not installed ({e}); deploy/setup.sh installs it")
    sys.exit(2)


def dims(value):
    return [d.dim_param or d.dim_value for d in value.type.tensor_type.shape.dim]


def check(path):
    model = onnx.load(path)
    onnx.checker.check_model(model, full_check=True)
    inferred = onnx.shape_inference.infer_shapes(model, check_type=True, strict_mode=True)
    inputs = [i.name for i in inferred.graph.input]
    if inputs != ['depth', 'goal', 'velocity']:
        raise ValueError(f"inputs are {inputs}, not depth, goal, velocity")
    batch = dims(inferred.graph.input[0])[0]
    outputs = {o.name: dims(o) for o in inferred.graph.output}
    if outputs != {'command': [batch, 3]}:
        raise ValueError(f"outputs are {outputs}, not command [{batch}, 3]")
    opset = [o.version for o in model.opset_import if o.domain in ('', 'ai.onnx')]
    keys = {p.key for p in model.metadata_props}
    for key in ('cfsnav.config', 'cfsnav.updates', 'cfsnav.source_crc32', 'cfsnav.camera.width'):
        if key not in keys:
            raise ValueError(f"metadata has no {key}")
    return f"opset {opset[0]}, {len(model.graph.node)} nodes, {len(model.graph.initializer)} initializers"


failed = 0
for path in sys.argv[1:]:
    try:
        print(f"{path}: accepted ({check(path)})")
    except Exception as e:  # the checker raises its own ValidationError, inference others
        print(f"{path}: REFUSED: {e}")
        failed = 1
sys.exit(failed)
