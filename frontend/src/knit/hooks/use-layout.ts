import { useQuery } from '@tanstack/react-query'
import { useState } from 'react'
import { queryKeys } from '@/common/query-keys'
import { useJob } from '@/common/use-job'
import { type Annotations, type LayoutJobResult, type TemplateResult, getLayout, startLayout, startTemplate } from '../api/knit'
import { serverFieldError } from '../model/limits'

/**
 * The quad layout: meshed as a job (one shape, or every size of a template as one layout), stored on the server
 * and fetched by its id: the one the last meshing job stored, or the one a reopened design names (a resource:
 * it outlives the job that made it).
 */
export function useLayout() {
  const layoutJob = useJob<LayoutJobResult>()
  const templateJob = useJob<TemplateResult>()
  const [openedLayoutId, setOpenedLayoutId] = useState<string | null>(null)
  // the meshes of the template, in the order they were sent (its positions come in that order)
  const [templateIds, setTemplateIds] = useState<string[]>([])
  const layoutId = layoutJob.result?.layout_id ?? openedLayoutId
  const layoutQuery = useQuery({
    queryKey: queryKeys.resource('knit', 'layout', layoutId), queryFn: () => getLayout(layoutId!), enabled: layoutId !== null,
    staleTime: Infinity,
  })
  const layout = layoutId !== null ? layoutQuery.data ?? null : null

  const mesh = (meshId: string, rulesDoc: Annotations, gridCm: number) => {
    setOpenedLayoutId(null)
    void layoutJob.start(() => startLayout(meshId, rulesDoc, gridCm))
  }
  /** Every size as one layout; the composition is placed on ``meshIds[0]`` (the one the rules were clicked on). */
  const meshTemplate = (meshIds: string[], rulesDoc: Annotations, gridCm: number) => {
    setTemplateIds(meshIds)
    void templateJob.start(() => startTemplate(meshIds, rulesDoc, gridCm))
  }
  const reset = () => {
    layoutJob.reset()
    setOpenedLayoutId(null)
    templateJob.reset()
  }
  /** A saved design's layout (or none). */
  const reopen = (id: string | null) => {
    layoutJob.reset()
    setOpenedLayoutId(id)
  }
  const gridServerError = serverFieldError(layoutJob.error?.problem.errors, 'grid_cm') ??
    serverFieldError(templateJob.error?.problem.errors, 'grid_cm')

  return {
    layoutJob, templateJob, layoutId, layoutQuery, layout, template: templateJob.result ?? null, templateIds,
    gridServerError, mesh, meshTemplate, reset, reopen,
  }
}

export type Layout = ReturnType<typeof useLayout>
