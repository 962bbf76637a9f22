# Specimens and the DEM puncture jobs (one per design point).


localrules:
    compile_kernels,
    collect_responses,


rule compile_kernels:
    # warm the numba cache once, so parallel DEM jobs never write it concurrently
    input:
        KERNEL_SOURCES,
        TABLE1,
    output:
        f"results/.kernels/{KERNEL_HASH}.ok",
    log:
        "logs/compile_kernels.log",
    message:
        "Compile the DEM kernels once"
    conda:
        "../envs/plugcal.yaml"
    script:
        "../scripts/compile_kernels.py"


rule generate_block:
    input:
        kernels=rules.compile_kernels.output,
        paper=TABLE1,
    output:
        block="results/blocks/seed{seed}.npz",
        stats="results/blocks/seed{seed}.json",
    log:
        "logs/generate_block/seed{seed}.log",
    benchmark:
        "results/benchmarks/generate_block/seed{seed}.tsv"
    params:
        cfg=lambda wildcards: block_slice(),
    priority: block_priority
    threads: 1
    resources:
        runtime=30,
        mem_mb=1000,
    message:
        "Specimen: block of seed {wildcards.seed}"
    conda:
        "../envs/plugcal.yaml"
    script:
        "../scripts/generate_block.py"


rule dem_puncture:
    input:
        point=point_file_of,
        block=block_of,
        kernels=rules.compile_kernels.output,
        sources=KERNEL_SOURCES,
        paper=TABLE1,
    output:
        directory("results/{stage}/runs/{run}"),
    log:
        "logs/dem_puncture/{stage}/{run}.log",
    benchmark:
        "results/benchmarks/dem_puncture/{stage}/{run}.tsv"
    params:
        cfg=lambda wildcards: dem_slice(),
        point=point_params_of,
        figures=lambda wildcards: wildcards.stage == "verify" and wildcards.run == "001",
    priority: dem_priority
    threads: 1
    resources:
        runtime=120,
        mem_mb=2000,
    message:
        "Stage {wildcards.stage}: DEM puncture run {wildcards.run}"
    conda:
        "../envs/plugcal.yaml"
    script:
        "../scripts/dem_puncture.py"


rule collect_responses:
    input:
        design="results/{stage}/design.csv",
        runs=lambda wildcards: expand(
            "results/{stage}/runs/{run}", stage=wildcards.stage, run=runs_of(wildcards.stage)
        ),
    output:
        "results/{stage}/responses.csv",
    log:
        "logs/collect_responses/{stage}.log",
    params:
        code=code_of("collect_responses"),
    message:
        "Stage {wildcards.stage}: collect the responses"
    conda:
        "../envs/plugcal.yaml"
    script:
        "../scripts/step.py"
