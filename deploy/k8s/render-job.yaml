# octrace on Kubernetes: the SLURM recipe (deploy/slurm) as an Indexed Job whose pod i
# renders samples i*SPP .. (i+1)*SPP-1 of the scene into part-i.exr (+ .ckpt) on a shared
# volume, and a merge
# Job that combines the checkpoints into final.exr. The flags are render-part.sbatch's and
# merge.sbatch's. Needs an image with octrace on PATH (for instance the bundle from
# scripts/bundle.sh) and a ReadWriteMany claim "octrace-shared" holding the scene and its
# models under /data. Run the render, wait for it, then the merge:
#   kubectl apply -f render-job.yaml -l step=render
#   kubectl wait --for=condition=complete --timeout=24h job/octrace-render
#   kubectl apply -f render-job.yaml -l step=merge
apiVersion: batch/v1
kind: Job
metadata:
  name: octrace-render
  labels:
    app: octrace
    step: render
spec:
  completionMode: Indexed
  completions: 32
  parallelism: 32
  backoffLimit: 3
  template:
    metadata:
      labels:
        app: octrace
        step: render
    spec:
      restartPolicy: Never
      containers:
        - name: render
          image: octrace:latest
          workingDir: /data
          env:
            - name: SCENE
              value: /data/scene.json
            - name: SPP
              value: "64"
          command: ["/bin/sh", "-c"]
          args:
            - octrace render "$SCENE" --first-sample "$((JOB_COMPLETION_INDEX * SPP))" --spp "$SPP" --out "part-$JOB_COMPLETION_INDEX.exr" -q
          volumeMounts:
            - name: shared
              mountPath: /data
      volumes:
        - name: shared
          persistentVolumeClaim:
            claimName: octrace-shared
---
apiVersion: batch/v1
kind: Job
metadata:
  name: octrace-merge
  labels:
    app: octrace
    step: merge
spec:
  completions: 1
  backoffLimit: 1
  template:
    metadata:
      labels:
        app: octrace
        step: merge
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: octrace:latest
          workingDir: /data
          command: ["/bin/sh", "-c"]
          args:
            - octrace merge part-*.exr.ckpt --out final.exr --checkpoint final.ckpt
          volumeMounts:
            - name: shared
              mountPath: /data
      volumes:
        - name: shared
          persistentVolumeClaim:
            claimName: octrace-shared
