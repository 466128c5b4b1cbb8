"""The F/T sensor's signal chain (sampling, bias, white noise, first-order low-pass, transport
delay), in Drake's C++ systems, and dropouts (station/sim/sensor_dropout.py)."""

import numpy as np
from pydrake.common import RandomDistribution
from pydrake.systems.primitives import (Adder, ConstantVectorSource, DiscreteTimeDelay, Gain, LinearSystem,
                                        RandomSource, ZeroOrderHold)

from drake_lfd.station.sim.sensor_dropout import DropoutHold


def add_sensor_model(builder, wrench_port, sensor, time_step):
    """Adds sampling, noise, bias, low-pass, delay and dropouts after a 6-vector wrench port;
    returns the output port.

    sensor: a scenario SensorModel. The wrench is sampled every `time_step` (the sensor's
    rate; one sample of latency, like a real sensor's converter), together with the plant's
    step: however often the sensor is read, the reaction is evaluated once a step. Noise is drawn at the
    same rate, from `sensor.seed`. The low-pass is exact for a first-order lag at that rate.
    A transport delay of `sensor.delay` s (whole steps) is a sampler that delays: it commutes
    with the bias and the low-pass (linear, time-invariant), and delayed white noise is white
    noise. Last, `sensor.dropouts`: the reader holds the last value over each window.
    """
    std = np.array([sensor.force_noise_std] * 3 + [sensor.torque_noise_std] * 3)
    bias = np.concatenate([sensor.force_bias, sensor.torque_bias])
    steps = round(sensor.delay / time_step)
    sample = builder.AddNamedSystem("ft_sample", DiscreteTimeDelay(time_step, steps, 6) if steps
                                    else ZeroOrderHold(time_step, 6))
    builder.Connect(wrench_port, sample.get_input_port())
    terms = [sample.get_output_port()]
    if np.any(std > 0):
        noise = builder.AddNamedSystem("ft_noise", RandomSource(
            RandomDistribution.kGaussian, 6, time_step))
        noise.set_name("ft_noise")
        scale = builder.AddNamedSystem("ft_noise_scale", Gain(std))
        builder.Connect(noise.get_output_port(0), scale.get_input_port())
        terms.append(scale.get_output_port())
    if np.any(bias != 0):
        terms.append(builder.AddNamedSystem("ft_bias", ConstantVectorSource(bias)).get_output_port())
    port = terms[0]
    if len(terms) > 1:
        adder = builder.AddNamedSystem("ft_sum", Adder(len(terms), 6))
        for i, term in enumerate(terms):
            builder.Connect(term, adder.get_input_port(i))
        port = adder.get_output_port()
    if sensor.lowpass_time_constant > 0:
        a = np.exp(-time_step / sensor.lowpass_time_constant)
        lowpass = builder.AddNamedSystem("ft_lowpass", LinearSystem(
            A=a * np.eye(6), B=(1 - a) * np.eye(6), C=np.eye(6), D=np.zeros((6, 6)),
            time_period=time_step))
        builder.Connect(port, lowpass.get_input_port())
        port = lowpass.get_output_port()
    if sensor.dropouts:
        dropout = builder.AddNamedSystem("ft_dropout", DropoutHold(sensor.dropouts, time_step))
        builder.Connect(port, dropout.get_input_port())
        port = dropout.get_output_port()
    return port
